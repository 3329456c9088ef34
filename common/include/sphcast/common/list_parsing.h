#ifndef sphcast_common_list_parsing_h
#define sphcast_common_list_parsing_h

#include <string>
#include <utility>
#include <vector>

namespace sphcast
{
  /**
   * Reading the small lists that input parameters hold as text: numbers
   * (`0.2, 0.1`), named entries (`name: rest; ...`) and tables
   * (`x1: y1, x2: y2`). Every function throws std::invalid_argument whose
   * message quotes the offending text, for the caller to wrap into an
   * InputError with the parameter's name.
   */
  namespace list_parsing
  {
    /// @p text without leading and trailing blanks (space, tab, CR, LF).
    std::string
    trim(const std::string &text);

    /**
     * The items of @p text between @p delimiter, each trimmed. Empty items
     * are kept (also a trailing one after a final delimiter), so that the
     * caller decides whether `a,,b` is an error; an empty @p text gives no
     * item.
     */
    std::vector<std::string>
    split(const std::string &text, const char delimiter);

    /// The items of @p text between @p delimiter, trimmed, blank ones
    /// dropped: for lists where `a;;b` and a trailing `;` mean nothing.
    std::vector<std::string>
    split_items(const std::string &text, const char delimiter);

    /**
     * The number in @p token (blanks around it allowed). The whole token
     * must be one finite number, otherwise std::invalid_argument
     * `'TOKEN' is not a number`.
     */
    double
    to_number(const std::string &token);

    /// The comma-separated numbers of @p text (to_number() each); an empty
    /// or blank @p text gives an empty list.
    std::vector<double>
    to_numbers(const std::string &text);

    /**
     * `name: rest` -> (name, rest), both trimmed, split at the first colon.
     * Throws when there is no colon or the name is empty.
     */
    std::pair<std::string, std::string>
    split_named(const std::string &entry);

    /**
     * The pairs of a table `x1: y1, x2: y2, ...` in the order written
     * (no check of the abscissae). Throws for an entry without a colon
     * (`table entry 'E' is not 'x: value'`) or with a part that is not a
     * number.
     */
    std::vector<std::pair<double, double>>
    to_table(const std::string &text);
  } // namespace list_parsing
} // namespace sphcast

#endif
