<?xml version="1.0" encoding="UTF-8"?>
<!--
  gaitcast DDS Security governance (signed by make-test-pki with the permissions CA).

  Every topic of the listed domains is protected:
  - allow_unauthenticated_participants false: a participant without a certificate from the
    identity CA is not even matched (it sees nothing and nobody sees it);
  - enable_join_access_control: a participant must also hold a grant in permissions.xml to join;
  - discovery, liveliness and RTPS messages encrypted (AES-GCM): topic names, type names and
    QoS are not readable on the wire either;
  - read/write access control on every topic, metadata and data encrypted.
  The domain range 0-232 covers every domain id (tests use their own); a deployment can narrow
  it to the one domain it uses. Element order matters to Fast DDS 2.9's parser.
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
