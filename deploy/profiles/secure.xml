<?xml version="1.0" encoding="UTF-8"?>
<!--
  gaitcast "secure" profile TEMPLATE: DDS Security on loopback.
  - authentication: builtin.PKI-DH (X.509 certificates from the identity CA, ECDH key agreement)
  - access control: builtin.Access-Permissions (signed governance.xml and permissions.xml)
  - encryption:     builtin.AES-GCM-GMAC (what governance.xml asks for: everything encrypted)

  One participant profile per identity (certificate): gaitcast_secure_<identity>, e.g.
  gaitcast_secure_estimator, gaitcast_secure_controller-1. A process uses the profile of the
  identity whose private key it may read:
      FASTRTPS_DEFAULT_PROFILES_FILE=<security dir>/profiles/secure.xml  + profile gaitcast_secure_<identity>

  Not usable as committed: the security plugins need file:///absolute/path URIs, so
  deploy/security/make-test-pki renders this file into its output folder for the identities it
  creates (deploy/profiles/render, with -s GAITCAST_SECURITY_DIR=/abs/dir -i <identity>...).
  For real keys, render it the same way over your own folder (docs/deployment.md).
  Placeholders:
    ${GAITCAST_SECURITY_DIR}  absolute folder with ca/, identities/, governance.smime, permissions.smime
    GAITCAST_IDENTITY         the block marked for-each-identity is repeated per identity (-i)

  Transport: UDPv4 whitelisted to 127.0.0.1, builtin transports off, no shared memory (as
  local.xml's gaitcast_local_udp). For two hosts, replace the <userTransports>, <builtin> and
  <defaultUnicastLocatorList> parts with those of exo-labpc.xml's profile for that host.
  Mistakes (a wrong path, a subject name not in permissions.xml, an expired or unsigned file)
  show only as "Cannot create participant": see docs/deployment.md, section 5, "When it fails".
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>gaitcast_secure_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- @for-each-identity -->
    <participant profile_name="gaitcast_secure_${GAITCAST_IDENTITY}">
      <rtps>
        <name>gaitcast-${GAITCAST_IDENTITY}</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>gaitcast_secure_udp_loopback</transport_id></userTransports>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file://${GAITCAST_SECURITY_DIR}/ca/identity_ca.cert.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file://${GAITCAST_SECURITY_DIR}/identities/${GAITCAST_IDENTITY}.cert.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file://${GAITCAST_SECURITY_DIR}/identities/${GAITCAST_IDENTITY}.key.pem</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file://${GAITCAST_SECURITY_DIR}/ca/permissions_ca.cert.pem</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file://${GAITCAST_SECURITY_DIR}/governance.smime</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file://${GAITCAST_SECURITY_DIR}/permissions.smime</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
    <!-- @end-for-each -->
  </profiles>
</dds>
