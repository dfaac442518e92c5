#include "dds/id_filter_factory.hpp"

#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

#include "dds/id_filter.hpp"

namespace gaitcast::dds {

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class IdContentFilter final : public fdds::IContentFilter {
 public:
  IdContentFilter(std::string expression, IdFilterSpec spec) : expression_(std::move(expression)), spec_(std::move(spec)) {}

  // Runs on the reader's receive thread for every sample: no allocation, no exception.
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    const auto id = leading_string(payload.data, payload.length);
    return !id || spec_.matches(*id);  // unreadable: let deserialization reject and count it
  }

  const std::string& expression() const { return expression_; }

 private:
  std::string expression_;
  IdFilterSpec spec_;
};

class IdFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char* type_name, const fdds::TopicDataType*,
                                     const char* filter_expression, const ParameterSeq& filter_parameters,
                                     fdds::IContentFilter*& filter_instance) override {
    const auto field = id_field_of(type_name == nullptr ? "" : type_name);
    if (!field) {
      EPROSIMA_LOG_ERROR(GAITCAST_DDS, "id filter: type " << (type_name ? type_name : "?") << " has no known id field");
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    // nullptr expression: only the parameters change (set_expression_parameters).
    std::string expression;
    if (filter_expression != nullptr) {
      expression = filter_expression;
    } else if (filter_instance != nullptr) {
      expression = static_cast<IdContentFilter*>(filter_instance)->expression();
    } else {
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    std::vector<std::string> parameters;
    for (fdds::LoanableCollection::size_type i = 0; i < filter_parameters.length(); ++i) {
      parameters.emplace_back(filter_parameters[i] == nullptr ? "" : filter_parameters[i]);
    }
    std::string error;
    auto spec = parse_id_filter(expression, parameters, error);
    if (!spec || spec->field != *field) {
      EPROSIMA_LOG_ERROR(GAITCAST_DDS, "id filter '" << expression << "' on " << type_name << ": "
                                                     << (spec ? "tests " + spec->field + ", not " + *field : error));
      return ReturnCode_t::RETCODE_BAD_PARAMETER;  // the old instance, if any, stays as it was
    }
    delete static_cast<IdContentFilter*>(filter_instance);
    filter_instance = new IdContentFilter(std::move(expression), std::move(*spec));
    return ReturnCode_t::RETCODE_OK;
  }

  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter_instance) override {
    delete static_cast<IdContentFilter*>(filter_instance);
    return ReturnCode_t::RETCODE_OK;
  }
};

}  // namespace

bool ensure_id_filter_registered(fdds::DomainParticipant& participant) {
  // One stateless factory for the whole process; participants only keep a pointer to it.
  static IdFilterFactory factory;
  if (participant.lookup_content_filter_factory(kIdFilterClass) != nullptr) return true;
  return participant.register_content_filter_factory(kIdFilterClass, &factory) == ReturnCode_t::RETCODE_OK;
}

}  // namespace gaitcast::dds
