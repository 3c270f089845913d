#pragma once
// Benchmarks get no CANNY_SOURCE_DIR from the build: take $CANNY_SOURCE_DIR,
// else the repository this file lies in. Include before the test fixtures.
#include <cstdlib>
#include <string>

#ifndef CANNY_SOURCE_DIR
inline const char* benchSourceDir() {
  if (const char* e = std::getenv("CANNY_SOURCE_DIR")) return e;
  static const std::string here = __FILE__;
  static const std::string dir = here.substr(0, here.rfind('/')) + "/../..";  // bench/ -> repository
  return dir.c_str();
}
#define CANNY_SOURCE_DIR benchSourceDir()
#endif
