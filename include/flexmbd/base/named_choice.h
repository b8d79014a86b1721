#pragma once

#include <flexmbd/base/input_error.h>

#include <array>
#include <string>
#include <utility>

namespace flexmbd
{
  /**
   * The names of an enum's values, as the .prm spells them ("Central difference") and as
   * messages and run_info.json give them: one table per enum, used both ways. The library
   * below app compares the enums; app/parameters parses each selection entry into one, once.
   */
  template <typename Enum, std::size_t N>
  using NamedChoices = std::array<std::pair<Enum, const char *>, N>;

  /** The name of @p value in @p names. */
  template <typename Enum, std::size_t N>
  std::string
  choice_name(const NamedChoices<Enum, N> &names, const Enum value)
  {
    for (const auto &[v, name] : names)
      if (v == value)
        return name;
    return "?";
  }

  /** The value named @p text in @p names (an entry's Patterns::Selection admits only these). */
  template <typename Enum, std::size_t N>
  Enum
  parse_choice(const NamedChoices<Enum, N> &names, const std::string &text)
  {
    for (const auto &[value, name] : names)
      if (text == name)
        return value;
    throw InputError("unknown choice '" + text + "'");
  }
} // namespace flexmbd
