# plexus_loop_check: the frequency-domain check of a fractional-order PI design (README.md). The
# analysis is plexus_std_fractional_pi's (plugins/std/fractional_pi/loop_analysis.h); the
# executable lands in <build>/bin.
add_executable(plexus_loop_check main.cpp "${CMAKE_SOURCE_DIR}/core/src/cli/arguments.cpp")
target_link_libraries(plexus_loop_check PRIVATE plexus_std_fractional_pi plexus_cli_headers)
set_target_properties(plexus_loop_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

if(PLEXUS_BUILD_TESTS)
  # The paper's IMU design (eq. 17, 18): crossover 1 rad/s, phase margin 100 deg.
  add_test(NAME tools/loop_check/imu_design
           COMMAND plexus_loop_check --kp 0.2702503 --ki 1.4920678 --lambda 0.9
                   --plant first_order --k 0.65 --tau 0.156)
  set_tests_properties(tools/loop_check/imu_design PROPERTIES PASS_REGULAR_EXPRESSION
    "crossover_rad_s 1\\.000[0-9]*\nphase_margin_deg 100\\.00[0-9]*\n")
  # The motor design of eq. 5 on eq. 4, with the Bode table.
  add_test(NAME tools/loop_check/motor_design
           COMMAND plexus_loop_check --kp 1.7595866 --ki 4.7817906 --lambda 0.8
                   --plant motor --pole 54.89 --k-enc 6 --bode)
  set_tests_properties(tools/loop_check/motor_design PROPERTIES PASS_REGULAR_EXPRESSION
    "crossover_rad_s 12\\.05[0-9]*\nphase_margin_deg 60\\.05[0-9]*\n.*w_rad_s,magnitude_db,phase_deg\n")
  add_test(NAME tools/loop_check/refuses_bad_lambda
           COMMAND plexus_loop_check --kp 1 --ki 1 --lambda 2 --plant motor --pole 1 --k-enc 1)
  set_tests_properties(tools/loop_check/refuses_bad_lambda PROPERTIES PASS_REGULAR_EXPRESSION
    "--lambda must lie strictly between 0 and 2")
endif()
