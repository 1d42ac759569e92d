#pragma once
// Messages quoted from libraries may hold line breaks; an error the program prints stays one line.
#include <string>

namespace neuroshard::tools {

inline std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

}  // namespace neuroshard::tools
