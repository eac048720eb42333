# sorter-clump-library: regenerates the checked-in clump libraries in data/clumps/.
# Included from engine/dem/clump/CMakeLists.txt.
add_executable(sorter-clump-library main.cc)
target_link_libraries(sorter-clump-library PRIVATE sorter_dem_clump sorter_build_info)
