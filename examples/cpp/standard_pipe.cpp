// The standard algorithm as an external estimator program (protocol 1,
// docs/external_estimators.md): read the header and the rows on stdin, answer each row with the
// distance so far on stdout, flushed. Standard C++ only.

#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "standard_algorithm.hpp"

namespace {

std::vector<std::string> split(const std::string& line, char by) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, by);) fields.push_back(f);
  return fields;
}

}  // namespace

int main() {
  std::string line;
  if (!std::getline(std::cin, line) || line.rfind("tunnelsim-estimator 1 ", 0) != 0) {
    std::cerr << "standard_pipe: expected protocol 1, got '" << line << "'\n";
    return 2;
  }
  std::map<std::string, std::string> options;
  std::map<std::string, size_t> column;
  while (column.empty() && std::getline(std::cin, line)) {
    const size_t space = line.find(' ');
    const std::string word = line.substr(0, space), rest = space == std::string::npos ? "" : line.substr(space + 1);
    if (word == "option") {
      const size_t gap = rest.find(' ');
      options[rest.substr(0, gap)] = gap == std::string::npos ? "" : rest.substr(gap + 1);
    } else if (word == "columns") {
      const std::vector<std::string> names = split(rest, ',');
      for (size_t i = 0; i < names.size(); ++i) column[names[i]] = i;
    } else {
      std::cerr << "standard_pipe: expected 'option' or 'columns', got '" << line << "'\n";
      return 2;
    }
  }
  try {
    example::Standard standard(example::StandardOptions::from(options));
    const size_t fx = column.at("pixel_flow_x_integral_rad"), fy = column.at("pixel_flow_y_integral_rad");
    const size_t gx = column.at("gyro_x_rate_integral_rad"), gy = column.at("gyro_y_rate_integral_rad");
    const size_t raw = column.at("range_raw_cm");
    while (std::getline(std::cin, line)) {
      const std::vector<std::string> v = split(line, ',');
      const double d = standard.update(std::stod(v.at(fx)), std::stod(v.at(fy)), std::stod(v.at(gx)),
                                       std::stod(v.at(gy)), std::stoi(v.at(raw)));
      std::printf("%.17g\n", d);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::cerr << "standard_pipe: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
