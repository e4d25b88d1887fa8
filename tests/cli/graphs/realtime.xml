<!-- Asks for SCHED_FIFO and a CPU: granted to root, refused (with a warning, not an error) to an
     unprivileged user. -->
<graph name="realtime">
  <executor priority="50" cpus="0"/>
  <component name="source" type="std/SignalSource" rate="1000">
    <output port="y" topic="y"/>
  </component>
</graph>
