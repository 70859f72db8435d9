# kinframe_scene: the VTK scene (no Qt), shared by the GUI's 3D view and the CLI's snapshots.
add_library(kinframe_scene STATIC src/scene.cpp src/trial_scene.cpp)
target_include_directories(kinframe_scene PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(kinframe_scene
  PUBLIC kinframe_core
  PRIVATE ${VTK_LIBRARIES} opencv_core opencv_imgproc opencv_videoio kinframe_warnings)
vtk_module_autoinit(TARGETS kinframe_scene MODULES ${VTK_LIBRARIES})
