cmake_minimum_required(VERSION 3.18)
project(furrow_core LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FURROW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)
# Debian 12's OpenImageIO CMake config names include paths of optional
# packages (OpenCV) that need not be installed, so locate it directly.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_path(IMATH_INCLUDE_DIR Imath/half.h PATH_SUFFIXES include REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)

file(GLOB_RECURSE FURROW_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
pybind11_add_module(_core ${FURROW_CORE_SOURCES})
target_include_directories(_core PRIVATE src ${OIIO_INCLUDE_DIR} ${IMATH_INCLUDE_DIR}/Imath)
target_link_libraries(_core PRIVATE embree TBB::tbb ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
target_compile_options(_core PRIVATE -Wall -Wextra -Wno-unused-parameter)
if(FURROW_SANITIZE)
  target_compile_options(_core PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(_core PRIVATE -fsanitize=address,undefined)
endif()

install(TARGETS _core LIBRARY DESTINATION furrow)
# The codeless schema plugin ships inside the package (furrow/plugin).
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/../plugin/plugInfo.json
              ${CMAKE_CURRENT_SOURCE_DIR}/../plugin/generatedSchema.usda
        DESTINATION furrow/plugin)
