#include "lcm_quiet.hpp"

#include <unistd.h>

#include <cstdio>

namespace simb {

// lcm_create prints its own complaints on stderr; catch them so a bad URL gives one
// line. Anything it says when it succeeds is passed on unchanged.
lcm_t* create_lcm_quietly(const std::string& url, std::string* said) {
  std::fflush(stderr);
  FILE* tmp = std::tmpfile();
  const int saved = dup(2);
  if (!tmp || saved < 0) {  // cannot redirect: let LCM speak for itself
    if (tmp) std::fclose(tmp);
    if (saved >= 0) close(saved);
    return lcm_create(url.c_str());
  }
  dup2(fileno(tmp), 2);
  lcm_t* l = lcm_create(url.c_str());
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::rewind(tmp);
  char buf[512];
  size_t n = std::fread(buf, 1, sizeof buf - 1, tmp);
  std::fclose(tmp);
  buf[n] = '\0';
  if (l) {
    std::fputs(buf, stderr);
    return l;
  }
  for (size_t i = 0; i < n; ++i)
    if (buf[i] == '\n') buf[i] = (i + 1 == n) ? '\0' : ' ';
  *said = n ? buf : "lcm_create failed";
  return nullptr;
}

}  // namespace simb
