# Executables: kinframe (GUI, gui/) and kinframe-cli (batch, headless, cli/: one file per
# subcommand, its options parsed there).
# The allocator both executables use (allocator.cpp: jemalloc's settings and a description);
# an object library, so that its malloc_conf is linked in even where nothing calls it.
add_library(kinframe_allocator OBJECT allocator.cpp allocator.h)
target_include_directories(kinframe_allocator PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(kinframe_allocator PRIVATE kinframe_warnings)
if(KINFRAME_USE_JEMALLOC)
  target_compile_definitions(kinframe_allocator PRIVATE KINFRAME_WITH_JEMALLOC)
  target_include_directories(kinframe_allocator PRIVATE "${KINFRAME_JEMALLOC_INCLUDE_DIR}")
  target_link_libraries(kinframe_allocator PUBLIC "${KINFRAME_JEMALLOC_LIBRARY}")
endif()

# kinframe-cli links core alone: its processing commands start without loading Qt, VTK and
# what they load (about 300 libraries, a quarter of a second). Its drawing commands (plot,
# report, video, snapshot) run kinframe-cli-render beside it: the same source with the scene
# and the widgets.
set(KINFRAME_CLI_SOURCES
  cli/main_cli.cpp cli/cli_common.cpp cli/cli_common.h cli/cli_requests.h
  cli/cli_info.cpp cli/cli_process.cpp cli/cli_process.h cli/cli_train.cpp cli/cli_train.h
  cli/cli_merge.cpp cli/cli_events.cpp cli/cli_init.cpp cli/cli_convert.cpp cli/cli_export.cpp
  cli/cli_import.cpp cli/cli_simulate.cpp cli/cli_plot.cpp cli/cli_report.cpp cli/cli_video.cpp
  cli/cli_snapshot.cpp)
add_executable(kinframe-cli ${KINFRAME_CLI_SOURCES})
target_link_libraries(kinframe-cli PRIVATE kinframe_allocator)
target_link_libraries(kinframe-cli PRIVATE kinframe_core CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb kinframe_warnings)
if(KINFRAME_BUILD_GUI)
  target_compile_definitions(kinframe-cli PRIVATE KINFRAME_RENDER_HELPER="kinframe-cli-render")
  add_executable(kinframe-cli-render ${KINFRAME_CLI_SOURCES} cli/cli_scene.cpp cli/cli_scene.h)
  target_link_libraries(kinframe-cli-render PRIVATE kinframe_allocator)
  target_link_libraries(kinframe-cli-render PRIVATE kinframe_core CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb kinframe_warnings)
  add_dependencies(kinframe-cli kinframe-cli-render)
  target_link_libraries(kinframe-cli-render PRIVATE kinframe_scene)
  target_compile_definitions(kinframe-cli-render PRIVATE KINFRAME_WITH_SCENE)

  set(CMAKE_AUTOMOC ON)
  # The application's controllers and window, shared by the executable and the GUI tests.
  add_library(kinframe_app STATIC
    gui/MainWindow.cpp gui/MainWindow.h gui/SessionController.cpp gui/SessionController.h
    gui/Menus.cpp gui/Menus.h gui/Panels.cpp gui/Panels.h gui/Playback.cpp gui/Playback.h
    gui/Views.cpp gui/Views.h gui/Render.cpp gui/Render.h
    gui/NewSessionWizard.cpp gui/NewSessionWizard.h
    gui/SessionMapsDialog.cpp gui/SessionMapsDialog.h)
  target_include_directories(kinframe_app PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/gui")
  target_link_libraries(kinframe_app PUBLIC kinframe_widgets Qt6::Widgets Qt6::Charts Qt6::Svg PRIVATE TBB::tbb kinframe_warnings)
  add_executable(kinframe gui/main_gui.cpp)
  target_link_libraries(kinframe PRIVATE kinframe_app kinframe_allocator kinframe_warnings)
  # `plot` draws the GUI's own panels offscreen (Qt's offscreen platform, no display needed)
  # with the widgets' panel drawing; the CLI never links the application library.
  target_sources(kinframe-cli-render PRIVATE cli/cli_panels.cpp cli/cli_panels.h)
  target_link_libraries(kinframe-cli-render PRIVATE kinframe_widgets)
  target_compile_definitions(kinframe-cli-render PRIVATE KINFRAME_WITH_PANELS)
endif()
# The CLI draws with the widgets alone (DESIGN.md): linking the application library is a mistake,
# and the processing executable links neither Qt nor VTK.
get_target_property(KINFRAME_CLI_LIBS kinframe-cli LINK_LIBRARIES)
foreach(lib kinframe_app kinframe_scene kinframe_widgets)
  if(lib IN_LIST KINFRAME_CLI_LIBS)
    message(FATAL_ERROR "kinframe-cli must not link ${lib}")
  endif()
endforeach()
if(TARGET kinframe-cli-render)
  get_target_property(KINFRAME_CLI_RENDER_LIBS kinframe-cli-render LINK_LIBRARIES)
  if("kinframe_app" IN_LIST KINFRAME_CLI_RENDER_LIBS)
    message(FATAL_ERROR "kinframe-cli-render must not link kinframe_app")
  endif()
endif()
