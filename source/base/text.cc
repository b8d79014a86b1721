#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace flexmbd::text
{
  std::string
  join(const std::vector<std::string> &pieces, const std::string &separator)
  {
    std::string s;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      s += (i ? separator : "") + pieces[i];
    return s;
  }

  std::string
  trim(const std::string &s)
  {
    const auto begin = s.find_first_not_of(" \t\r\n");
    if (begin == std::string::npos)
      return "";
    const auto end = s.find_last_not_of(" \t\r\n");
    return s.substr(begin, end - begin + 1);
  }

  std::vector<std::string>
  split(const std::string &s, const char separator)
  {
    std::vector<std::string> pieces;
    std::stringstream        stream(s);
    std::string              piece;
    while (std::getline(stream, piece, separator))
      {
        piece = trim(piece);
        if (!piece.empty())
          pieces.push_back(piece);
      }
    return pieces;
  }

  double
  parse_double(const std::string &s, const std::string &what)
  {
    const std::string t     = trim(s);
    char             *end   = nullptr;
    const double      value = std::strtod(t.c_str(), &end);
    check_input(!t.empty() && end != nullptr && *end == '\0',
                what + ": '" + s + "' is not a number");
    check_input(std::isfinite(value), what + ": '" + s + "' is not a finite number");
    return value;
  }

  std::map<std::string, double>
  parse_assignments(const std::string &s, const std::string &what)
  {
    std::map<std::string, double> values;
    for (const auto &pair : split(s))
      {
        const auto eq = pair.find('=');
        check_input(eq != std::string::npos && eq > 0,
                    what + ": expected name=value, got '" + pair + "'");
        values[trim(pair.substr(0, eq))] = parse_double(pair.substr(eq + 1), what);
      }
    return values;
  }

  dealii::Tensor<1, 3>
  parse_point(const std::string &s, const std::string &what)
  {
    const auto pieces = split(s, ',');
    check_input(pieces.size() == 3,
                what + ": expected three comma-separated numbers, got '" + s + "'");
    dealii::Tensor<1, 3> p;
    for (unsigned int d = 0; d < 3; ++d)
      p[d] = parse_double(pieces[d], what);
    return p;
  }
} // namespace flexmbd::text
