# sorter-field-import: a CFD export (CSV) -> a grid air-field file (HDF5). Included from
# storage/CMakeLists.txt; it needs the engine's fluid part for the importer.
if(TARGET sorter_fluid)
  add_executable(sorter-field-import main.cc)
  target_link_libraries(sorter-field-import PRIVATE sorter_fluid sorter_storage sorter_build_info CLI11::CLI11)
endif()
