# lcnp-studio (Dear ImGui 1.86 + GLFW + OpenGL 3): see the GUI issue. Nothing here yet.
