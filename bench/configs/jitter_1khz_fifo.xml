<!-- As jitter_1khz.xml, with the executor thread at SCHED_FIFO priority 80 (needs CAP_SYS_NICE;
     plexus warns and runs normally otherwise). bench/run.sh runs it when JITTER_FIFO=1, against
     the bare loop under chrt -f 80. -->
<graph name="bench_jitter_fifo">
  <executor priority="80"/>
  <component name="probe" type="bench/PeriodProbe" rate="1000">
    <param name="label" value="plexus_1khz_fifo"/>
  </component>
</graph>
