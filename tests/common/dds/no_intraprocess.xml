<?xml version="1.0" encoding="UTF-8"?>
<!--
  Test-only library settings. Fast DDS delivers samples between participants
  of one process without touching the transport (intraprocess delivery); the
  DDS tests run two participants in one process but must exercise the
  profile's transport, so they load this file first.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
</dds>
