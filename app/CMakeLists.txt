# Executables: kinframe (GUI) and kinframe-cli (batch, headless).
add_executable(kinframe-cli main_cli.cpp)
target_link_libraries(kinframe-cli PRIVATE kinframe_core CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb kinframe_warnings)
if(KINFRAME_BUILD_GUI)
  target_link_libraries(kinframe-cli PRIVATE kinframe_scene)
  target_compile_definitions(kinframe-cli PRIVATE KINFRAME_WITH_SCENE)

  set(CMAKE_AUTOMOC ON)
  add_executable(kinframe main_gui.cpp MainWindow.cpp MainWindow.h)
  target_link_libraries(kinframe PRIVATE kinframe_widgets Qt6::Widgets kinframe_warnings)
endif()
