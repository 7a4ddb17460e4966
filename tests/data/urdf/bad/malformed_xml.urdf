<!-- expect: malformed_xml.urdf:4: malformed XML (XML_ERROR_MISMATCHED_ELEMENT) -->
<robot name="bad">
  <link name="base">
    <inertial>
  </link>
</robot>
