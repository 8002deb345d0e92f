#pragma once
// Text made safe for XML and HTML (text and attribute values): the JUnit file and the HTML report
// carry names and messages from scenario files and the DUT, which may hold anything.
#include <string>
#include <string_view>

namespace hil::rig {

// Escapes & < > " ' and keeps the text well-formed: control characters other than tab and newline
// are dropped (XML 1.0 forbids them), bytes that are not UTF-8 become U+FFFD. In attribute values
// a parser folds tab and newline into spaces, so attribute_escape() writes them as &#9; / &#10;.
std::string markup_escape(std::string_view text);
std::string attribute_escape(std::string_view text);

}  // namespace hil::rig
