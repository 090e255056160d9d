# A project outside ciscal that uses it through find_package, as a user's
# would; built by the find_package_consumer test against an install.
cmake_minimum_required(VERSION 3.16)
project(ciscal_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ciscal REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE ciscal::pa1)
