# ParaView opens a sorting run's snapshots, scene and jet grid, and the render script draws
# them (clients/paraview/render_sorting.py): Debian's pvpython, with an Xvfb display of its
# own for the OpenGL context (with_xvfb.sh; the bootstrap installs python3-paraview, xvfb
# and xauth).
find_program(SORTER_PVPYTHON pvpython)
find_program(SORTER_XVFB Xvfb)
if(TARGET sorter-sim AND SORTER_PVPYTHON AND SORTER_XVFB)
  add_test(NAME paraview_sorting_snapshots
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/with_xvfb.sh ${SORTER_PVPYTHON} --force-offscreen-rendering
      ${CMAKE_CURRENT_SOURCE_DIR}/paraview_test.py $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR}/scenarios
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/paraview)
  set_tests_properties(paraview_sorting_snapshots PROPERTIES LABELS paraview TIMEOUT 600)
endif()
