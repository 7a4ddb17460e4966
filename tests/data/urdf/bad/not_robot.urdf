<!-- expect: the root element is <sdf>, not <robot> -->
<sdf version="1.6">
  <model name="x"/>
</sdf>
