// lcm_create without its stderr chatter, so a bad URL gives one line of our own.
#pragma once
#include <lcm/lcm.h>

#include <string>

namespace simb {

// Creates an LCM instance for url. On failure returns nullptr and puts what LCM said,
// flattened to one line, in *said. Anything LCM prints when it succeeds goes to stderr.
lcm_t* create_lcm_quietly(const std::string& url, std::string* said);

}  // namespace simb
