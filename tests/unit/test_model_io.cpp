#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model/model_io.hpp"
#include "model_fixture.hpp"

namespace gaitcast {
namespace {

TEST(ModelIo, JsonRoundTripIsExact) {
  const GaitModel a = testing::make_random_model(4, 6, 3);
  const GaitModel b = model_from_json(model_to_json(a));
  EXPECT_EQ(b.modes(), 4);
  EXPECT_EQ(b.harmonics(), 6);
  EXPECT_EQ(a.joint_coefficients(), b.joint_coefficients());  // bit-exact
  EXPECT_EQ(a.event_modes(), b.event_modes());
  EXPECT_EQ(a.event_mean(), b.event_mean());
  EXPECT_EQ(a.sigma2(), b.sigma2());
  EXPECT_EQ(a.stats().latent_max, b.stats().latent_max);
  EXPECT_EQ(b.provenance().files.size(), 1u);
  EXPECT_EQ(b.provenance().strides_rejected.at("stride time out of range"), 2);
  EXPECT_EQ(model_to_json(a), model_to_json(b));
}

TEST(ModelIo, SaveAndLoadFile) {
  const GaitModel a = testing::make_random_model(2, 3, 4);
  const std::string path = ::testing::TempDir() + "/model_io_test.json";
  save_model(a, path);
  const GaitModel b = load_model(path);
  EXPECT_EQ(a.joint_coefficients(), b.joint_coefficients());
  std::remove(path.c_str());
}

std::string expect_error(const std::string& text) {
  try {
    model_from_json(text, "m.json");
  } catch (const ModelFormatError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for edited model";
  return "";
}

TEST(ModelIo, TruncatedFileIsRejected) {
  const std::string text = model_to_json(testing::make_random_model(3, 4));
  for (std::size_t cut : {std::size_t{0}, text.size() / 3, text.size() / 2, text.size() - 3}) {
    const std::string msg = expect_error(text.substr(0, cut));
    EXPECT_NE(msg.find("m.json"), std::string::npos) << msg;
  }
}

TEST(ModelIo, EditedFilesGiveSpecificErrors) {
  const std::string text = model_to_json(testing::make_random_model(3, 4));
  auto edit = [&](auto&& fn) {
    nlohmann::json j = nlohmann::json::parse(text);
    fn(j);
    return expect_error(j.dump());
  };
  EXPECT_NE(edit([](auto& j) { j["schema_version"] = 99; }).find("unsupported version 99"), std::string::npos);
  EXPECT_NE(edit([](auto& j) { j["format"] = "other"; }).find("/format"), std::string::npos);
  EXPECT_NE(edit([](auto& j) { j["joints"]["knee"]["mean"]["cos"].erase(0); }).find("/joints/knee/mean/cos"),
            std::string::npos);
  EXPECT_NE(edit([](auto& j) { j["joints"]["hip"]["modes"].erase(0); }).find("/joints/hip/modes"), std::string::npos);
  EXPECT_NE(edit([](auto& j) { j["events"]["HO"]["modes"][1] = "x"; }).find("/events/HO/modes/1"), std::string::npos);
  EXPECT_NE(edit([](auto& j) { j["sigma2"] = -1.0; }).find("/sigma2"), std::string::npos);
  EXPECT_NE(edit([](auto& j) { j["hyperparameters"]["modes"] = 1000; }).find("/hyperparameters/modes"),
            std::string::npos);
  EXPECT_NE(edit([](auto& j) { j.erase("training"); }).find("/training"), std::string::npos);
  EXPECT_NE(edit([](auto& j) { j["training"]["stride_time_s"]["min"] = 5.0; }).find("stride_time_s"),
            std::string::npos);
  EXPECT_NE(expect_error("[1,2]").find("top level"), std::string::npos);
  // NaN is not valid JSON; a literal 1e999 overflows to inf and must be refused too.
  std::string inf_text = text;
  const auto pos = inf_text.find("\"sigma2\": ");
  ASSERT_NE(pos, std::string::npos);
  inf_text.replace(pos, 10, "\"sigma2\": 1e999, \"x\": ");
  EXPECT_FALSE(expect_error(inf_text).empty());
}

TEST(ModelIo, MissingFileNamesIt) {
  try {
    load_model("/nonexistent/model.json");
    FAIL();
  } catch (const ModelFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace gaitcast
