# ParaView opens a sorting run's snapshots, scene and jet grid, and the render script draws
# them (clients/paraview/render_sorting.py): Debian's pvpython, under xvfb-run for its
# OpenGL context (the bootstrap installs python3-paraview, xvfb and xauth).
find_program(SORTER_PVPYTHON pvpython)
find_program(SORTER_XVFB_RUN xvfb-run)
if(TARGET sorter-sim AND SORTER_PVPYTHON AND SORTER_XVFB_RUN)
  add_test(NAME paraview_sorting_snapshots
    COMMAND ${SORTER_XVFB_RUN} -a ${SORTER_PVPYTHON} --force-offscreen-rendering
      ${CMAKE_CURRENT_SOURCE_DIR}/paraview_test.py $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR}/scenarios
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/paraview)
  set_tests_properties(paraview_sorting_snapshots PROPERTIES LABELS paraview TIMEOUT 600)
endif()
