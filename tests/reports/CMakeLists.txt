# The report generator is Python (Debian's python3 + matplotlib + numpy): one unittest suite that
# builds fixture results folders, renders them and checks the HTML, the PNGs and a golden table.
add_test(NAME reports.smoke
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/reports/test_report.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reports.smoke PROPERTIES TIMEOUT 300 LABELS "reports")
# The top-down scene picture of `leash record` (reports/scene_figure.py) on a hand-made episode.
add_test(NAME reports.scene_figure
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/reports/test_scene_figure.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reports.scene_figure PROPERTIES TIMEOUT 120 LABELS "reports")
# The navigation figures of follow runs (reports/leash_report/nav_figures.py) on a hand-made results folder.
add_test(NAME reports.nav_figures
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/reports/test_nav_figures.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reports.nav_figures PROPERTIES TIMEOUT 120 LABELS "reports")
# The track figure of follow runs without truth (reports/leash_report/track_figures.py) on a hand-made folder.
add_test(NAME reports.track_figures
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/reports/test_track_figures.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reports.track_figures PROPERTIES TIMEOUT 120 LABELS "reports")
# The closed-loop figure of follow runs (reports/leash_report/loop_figures.py) on a hand-made folder.
add_test(NAME reports.loop_figures
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/reports/test_loop_figures.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reports.loop_figures PROPERTIES TIMEOUT 120 LABELS "reports")
