// The project's one `${name}` substitution. The closure tool's set-up paths (${DSPILE_LMP} from the environment),
// its [model] command template, the prepared-packing path and the include paths of LIGGGHTS inputs (which also
// know the one-letter form $x) go through it, and so do the file templates of the inputs' variable tables
// (liggghts_src/commands/variable_table.cpp).
#pragma once
#include <optional>
#include <string>

namespace dspile {

// Replaces every ${name} in `text` by lookup(name) (a std::optional<std::string>); a name the lookup does not know
// (std::nullopt) and an unterminated "${" stay as written, so a later pass can still fill them. With
// `one_letter_names`, a '$' followed by any other character x is also looked up as the name "x" (LIGGGHTS' $x).
template <class Lookup>
std::string substitute(const std::string& text, Lookup&& lookup, bool one_letter_names = false) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '$' && i + 1 < text.size()) {
      std::string name;
      size_t last;   // index of the last character of the reference
      if (text[i + 1] == '{') {
        last = text.find('}', i);
        if (last == std::string::npos) { out += text.substr(i); break; }
        name = text.substr(i + 2, last - i - 2);
      } else if (one_letter_names) {
        name = text.substr(i + 1, 1);
        last = i + 1;
      } else {
        out += text[i];
        continue;
      }
      if (std::optional<std::string> value = lookup(name)) {
        out += *value;
        i = last;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

}  // namespace dspile
