<!-- The neck's UDP closed loop as one system: the simulated neck (plant_udp.xml: three simulated
     iPOS drives behind a cannelloni UDP tunnel, the IMU's inclination over DDS) and the controller
     (closed_loop_udp.xml: the motor loops on the tunnel's other end, the IMU loop on the
     inclination from DDS, the interlock), each a `plexus run` process of its own on DDS domain 7,
     on the wall clock (the two processes share no lockstep clock).
       plexus check configs/neck/udp.system.xml    # both graphs, and neck/inclination between them
       plexus launch configs/neck/udp.system.xml   # until Ctrl-C
     The plant starts first: the controller's drives give it their boot_timeout_ms (2 s) to answer.
     Ctrl-C stops them in reverse order, the controller first, so that its last commands reach
     drives that still listen. Neither restarts by itself: a drive that lost its master is
     reset by the operator (configs/neck/README.md).
     On two machines (the plant on a Raspberry Pi in front of the neck's can0, as hardware.xml),
     declare them and place each process; `plexus launch FILE` on each computer runs its own:
       <machine name="pi" address="192.168.1.20"/>
       <machine name="laptop" address="192.168.1.10"/>
       <process name="plant" machine="pi" graph="plant_udp.xml"/>
     and the tunnel's addresses in the bus URLs (docs/deployment.md). -->
<system name="neck_udp" domain="7">
  <process name="plant" graph="plant_udp.xml"/>
  <process name="controller" graph="closed_loop_udp.xml" stop_timeout_ms="3000"/>
</system>
