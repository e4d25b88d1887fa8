<!-- Period jitter of a 1 kHz wall-clock component (docs/performance.md, item f); run with
     plexus run bench/configs/jitter_1khz.xml --duration 20 --no-dds. -->
<graph name="bench_jitter">
  <component name="probe" type="bench/PeriodProbe" rate="1000">
    <param name="label" value="plexus_1khz"/>
  </component>
</graph>
