#pragma once
// OpenGL 3.3 core entry points: Mesa's libGL exports them all, so prototypes are enough (no loader).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
