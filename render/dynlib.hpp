// Libraries the renderer opens on first use (dlopen), not at start-up: libOSMesa pulls in LLVM and
// costs ~60-80 ms of relocations and static constructors per process, and cairo brings FreeType,
// fontconfig and pixman; commands that draw nothing (run without image options, scene, compare,
// train, view) must not pay for them (issue 12, docs/performance.md).
#pragma once

#include <initializer_list>
#include <string>

namespace multinav::render {

/// Opens the first library of `sonames` that loads (RTLD_NOW | RTLD_LOCAL) and returns its handle.
/// Throws RenderError ("cannot load <what> (<sonames>): <reason>; install <package>") otherwise.
void* open_library(std::initializer_list<const char*> sonames, const char* what,
                   const char* package);

/// The address of `name` in `handle`; throws RenderError naming the library and the symbol.
void* library_symbol(void* handle, const char* name, const char* what);

/// Fills `fn` with `name` from `handle` (a typed wrapper of library_symbol).
template <class F>
void bind_symbol(F& fn, void* handle, const char* name, const char* what) {
  fn = reinterpret_cast<F>(library_symbol(handle, name, what));
}

}  // namespace multinav::render
