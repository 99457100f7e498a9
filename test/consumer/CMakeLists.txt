# A downstream project, as a user writes one: it finds CGAL and the installed
# package, and nothing of the source tree (test/CMakeLists.txt runs it against
# an install into a scratch prefix).
cmake_minimum_required(VERSION 3.16)
project(daqm_consumer LANGUAGES CXX)
find_package(CGAL 5.5 REQUIRED)
find_package(Deformation_aware_quad_meshing 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE CGAL::CGAL Deformation_aware_quad_meshing::Deformation_aware_quad_meshing)
