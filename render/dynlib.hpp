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

/// A table of a library's functions: `struct Api` with one pointer member per name of the
/// X-macro list `FUNCTIONS` (each member typed as the function of that name in the headers).
#define MULTINAV_LIBRARY_API(Api, FUNCTIONS) \
  struct Api {                               \
    FUNCTIONS(MULTINAV_LIBRARY_API_MEMBER)   \
  }
#define MULTINAV_LIBRARY_API_MEMBER(name) decltype(&::name) name = nullptr;

/// The one `Api` of the process: on the first call (thread-safe) opens the library as
/// open_library(sonames, what, package) does and fills the table with `bind(api, handle, what)`.
template <class Api, class Bind>
const Api& library_api(std::initializer_list<const char*> sonames, const char* what,
                       const char* package, Bind bind) {
  static const Api api = [&] {
    Api a;
    bind(a, open_library(sonames, what, package), what);
    return a;
  }();
  return api;
}

}  // namespace multinav::render
