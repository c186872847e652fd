# The renderer library: OSMesa, colour maps, text, strip charts, PNG and video.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(glm REQUIRED)
file(GLOB SLOSH_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slosh_render STATIC ${SLOSH_RENDER_SOURCES})
add_library(slosh::render ALIAS slosh_render)
target_include_directories(slosh_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE /usr/include/stb)
target_link_libraries(slosh_render PUBLIC slosh::sim PRIVATE PkgConfig::OSMESA glm::glm slosh_warnings)
