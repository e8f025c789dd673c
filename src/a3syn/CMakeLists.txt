# One library per module group; dependencies point down DESIGN.md section 3's list only.
add_subdirectory(core)
add_subdirectory(asset)
add_subdirectory(rig)
add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(corr)
add_subdirectory(optim)
