# `leash gate` end to end (tests/cli/test_gate.py): bad input and --update on hand-made summaries, and
# the project's own gate, the smoke specs against reports/baselines/, each passing as committed and
# failing on a deliberately worse build. One CTest entry per group so that they run in parallel.
foreach(group errors aoa follow)
  add_test(NAME cli.gate_${group}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_gate.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR} ${group})
  set_tests_properties(cli.gate_${group} PROPERTIES TIMEOUT 300)
endforeach()
# Label `baseline`: the committed baselines are Release measurements, and their runtime ratios (the
# tracker's time over the RF simulator's) do not hold in the sanitizer build (0.41 in Release, 2.40 under
# ASan), so these two run in the Release step only; the gate's code runs under the sanitizers in test_gate
# and cli.gate_errors.
set_tests_properties(cli.gate_aoa cli.gate_follow PROPERTIES LABELS baseline)
