<graph>
  <stage name="a" type="testkit.counter" rate_hz="10">
    <param name="stop_after" value="3">  <!-- expect: malformed XML: an element is not closed, or closed by the wrong end tag (<param>) -->
  </stage>
</graph>
