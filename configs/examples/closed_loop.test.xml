<!-- Integration test of the example closed loop (closed_loop.xml): the PID tracks the square-wave
     setpoint (+1 for 2.5 s, then -1) through the first-order plant. Run: plexus test THIS_FILE
     The recorder is removed: a test writes no files into the directory it runs in.

     The loop is linear while the command stays inside its limits, and then has a closed form,
     exact for the discrete loop that runs (not an approximation of the continuous one):
     - The plant (tau 0.5 s) is exact for an input held over each of its 1 ms steps, and the PID
       (100 Hz, T = 0.01 s) holds its command for ten of them: over one controller period
       y[j+1] = a y[j] + (1 - a) u[j], a = exp(-T / tau) = exp(-0.02). In each tick the plant
       writes first, so the PID sees y[j]; unsaturated, u[j] = kp e[j] + I[j] with
       I[j] = I[j-1] + ki T e[j] and e[j] = r - y[j] (pid_law.h; kp 4, ki 8).
     - With x[j] = (y[j] - r, I[j-1] - r), x[j+1] = M x[j], M = [[a - (1-a)(kp + ki T), 1 - a],
       [-ki T, 1]]. Its eigenvalues solve l^2 - (1 + a - (1-a)(kp + ki T)) l + a - (1-a) kp = 0:
       l1 = 0.9804539080434259, l2 = 0.9189553523548909. So y[j] = r + A l1^j + B l2^j, with A, B
       from y[0] - r and y[1] - r = -(a - (1-a)(kp + ki T)) (r - y[0]) + (1 - a)(I[-1] - r).
       (ki / kp = 1 / tau: the continuous PI cancels the plant's pole; l1 stays near a.)
     - Step up from rest (y[0] = 0, I[-1] = 0, r = 1): A = -0.004150255787521373,
       B = -0.9958497442124786; y(0.1 s) = y[10] = 0.56889449766764, y[20] = 0.81351494223174,
       y[50] = 0.98390147847886, y[100] = 0.99921087319143. The command, 4.08 at most, stays
       within +-5: no saturation.
     - Step down at 2.5 s (j = 250) to r = -1: v = kp e + I is -7.16 < -5, so the command is -5,
       and clamping anti-windup holds I at I[249] = 1 - 1 - ki T (A (1 - l1^250) / (1 - l1) +
       B (1 - l2^250) / (1 - l2)) = 0.99987784739708. While saturated y[250 + n] =
       -5 + (y[250] + 5) a^n, y[250] = 0.99997015442143; v is -4.83 at n = 5, back within the
       limit. From j = 255 the loop is linear again from x[255] = (y[255] + 1, I[249] + 1):
       A = 0.18974296024390824, B = 1.2392545425755994, with j - 255 for j:
       y[260] = -0.01594669041753, y[300] = -0.89431534175229.
     The values are asserted to 1e-9; the rounding of the plant's ten steps per period and of the
     sums is around 1e-14. A change of kp (2 kp: the step up saturates), of ki, of the anti-windup
     (none: I winds down to 0.18 by the sixth saturated period, and y[300] = -0.98436) or of the plant fails them, and
     tests/CMakeLists.txt runs this file with each of those changes and requires it to fail. -->
<test name="closed_loop" graph="closed_loop.xml" duration="5">
  <remove component="recorder"/>

  <!-- The step up at t = 0: the closed form, then settling and overshoot -->
  <expect_value topic="plant_output" field="value" at="0.1" equals="0.56889449766764" tolerance="1e-9"/>
  <expect_value topic="plant_output" field="value" at="0.2" equals="0.81351494223174" tolerance="1e-9"/>
  <expect_value topic="plant_output" field="value" at="0.5" equals="0.98390147847886" tolerance="1e-9"/>
  <expect_value topic="plant_output" field="value" at="1" equals="0.99921087319143" tolerance="1e-9"/>
  <expect_settles topic="plant_output" field="value" target="1" band="0.02" within="0.6" to="2.5"/>
  <expect_overshoot topic="plant_output" field="value" final="1" max_percent="0" to="2.5"/>
  <!-- The step down at t = 2.5 s: saturated at -5 for five periods, then linear again -->
  <expect_value topic="plant_output" field="value" at="2.5" equals="0.99997015442143" tolerance="1e-9"/>
  <expect_value topic="plant_output" field="value" at="2.55" equals="0.42899750281951" tolerance="1e-9"/>
  <expect_value topic="plant_output" field="value" at="2.6" equals="-0.01594669041753" tolerance="1e-9"/>
  <expect_value topic="plant_output" field="value" at="3" equals="-0.89431534175229" tolerance="1e-9"/>
  <expect_settles topic="plant_output" field="value" target="-1" band="0.02" within="1.3"
                  from="2.5"/>
  <expect_overshoot topic="plant_output" field="value" final="-1" max_percent="0" from="2.5"/>
  <!-- Tracking: once settled (the window ends before the step down), and over the whole run -->
  <expect_error topic="plant_output" field="value" reference_topic="setpoint" metric="max"
                max="0.01" from="1" to="2.49"/>
  <expect_error topic="plant_output" field="value" reference_topic="setpoint" metric="rms"
                max="0.3"/>
  <!-- Timing and health -->
  <expect_rate topic="command" min_hz="100"/>
  <expect_rate topic="plant_output" min_hz="1000"/>
  <expect_deadline component="controller" port="measurement" max="0.002"/>
  <expect_state component="controller" state="fault" expect="never"/>
  <expect_state component="plant" state="active" from="4.9"/>
</test>
