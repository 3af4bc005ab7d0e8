#include "render/dynlib.hpp"

#include <dlfcn.h>

#include "render/render.hpp"

namespace multinav::render {

void* open_library(std::initializer_list<const char*> sonames, const char* what,
                   const char* package) {
  std::string tried, reason;
  for (const char* name : sonames) {
    if (void* h = dlopen(name, RTLD_NOW | RTLD_LOCAL)) return h;
    if (const char* e = dlerror()) reason = e;
    tried += (tried.empty() ? "" : ", ") + std::string(name);
  }
  throw RenderError("cannot load " + std::string(what) + " (" + tried + "): " + reason +
                    "; install " + package);
}

void* library_symbol(void* handle, const char* name, const char* what) {
  dlerror();
  void* p = dlsym(handle, name);
  if (!p) {
    throw RenderError("cannot load " + std::string(what) + ": the library has no symbol " +
                      std::string(name));
  }
  return p;
}

}  // namespace multinav::render
