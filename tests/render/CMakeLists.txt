# tests for render
multinav_add_test(render_test render_test.cpp LIBS multinav_render multinav_stb)
