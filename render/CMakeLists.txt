# render: off-screen OSMesa drawing of saved reports (path plots, frames, training curves); the core never includes it.
add_library(multinav_render INTERFACE)
