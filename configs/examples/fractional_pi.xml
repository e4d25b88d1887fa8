<!-- A fractional-order PI (std/FractionalPi) on a first-order plant: the soft neck's IMU loop,
     eq. 18, C(s) = 0.2702503 + 1.4920678 s^-0.9, on eq. 17, G(s) = 0.65 / (0.156 s + 1), at the
     paper's Ts = 0.025 s (40 Hz), the plant integrated at 1 kHz. A unit reference step at 1 s.
     Run: plexus run configs/examples/fractional_pi.xml --sim --duration 30
     Check the design: plexus_loop_check --kp 0.2702503 --ki 1.4920678 --lambda 0.9
                       --plant first_order --k 0.65 --tau 0.156 -->
<graph name="fractional_pi" seed="1">
  <component name="reference" type="std/SignalSource" rate="40">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="1.0"/>
    <param name="start_time" value="1.0"/>
    <output port="y" topic="setpoint"/>
  </component>

  <component name="controller" type="std/FractionalPi" rate="40">
    <param name="kp" value="0.2702503"/>
    <param name="ki" value="1.4920678"/>
    <param name="lambda" value="0.9"/>
    <param name="discretisation" value="grunwald_letnikov"/>
    <param name="memory" value="400"/>
    <param name="output_min" value="-10.0"/>
    <param name="output_max" value="10.0"/>
    <input port="reference" topic="setpoint"/>
    <input port="measurement" topic="plant_output"/>
    <output port="command" topic="command"/>
  </component>

  <component name="plant" type="std/FirstOrderPlant" rate="1000">
    <param name="gain" value="0.65"/>
    <param name="time_constant" value="0.156"/>
    <input port="u" topic="command"/>
    <output port="y" topic="plant_output"/>
  </component>
</graph>
