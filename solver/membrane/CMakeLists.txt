# Spring model of the membrane (Eqs. 1, 2, 5, A3), polygon geometry and the shape.csv contract.
add_library(rbc_membrane polygon.cpp spring_energy.cpp shape_file.cpp)
target_include_directories(rbc_membrane PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_membrane PUBLIC Eigen3::Eigen rbc_common PRIVATE rbc_build_flags)

rbc_add_gtest(test_membrane LABEL unit TIMEOUT 60
  SOURCES tests/test_polygon.cpp tests/test_spring_energy.cpp tests/test_shape_file.cpp
  LIBRARIES rbc_membrane)
