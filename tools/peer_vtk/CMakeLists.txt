# strata_peer_files (tools/peer_vtk/README.md): exports a scene for VTK's ray caster and reads VTK's
# image back, so that the peer's error is measured against Strata's reference like any render.
add_executable(strata_peer_files peer_files.cpp)
target_link_libraries(strata_peer_files PRIVATE strata_engine)
