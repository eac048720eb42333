# The valves of the nozzle bar (PHYSICS.md §5): command scheduling in instantaneous and
# lagged mode, the nozzle log and the per-nozzle opening fraction the jets are scaled by.
# Standard library only (plus the engine's header-only error type).
add_library(sorter_sorting_valves STATIC valve_bank_config.cc valve_bank.cc)
target_include_directories(sorter_sorting_valves PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_sorting_valves PUBLIC sorter_state_stream)
