#pragma once
/// Text from a file, made safe to print in a message or a terminal.

#include <string>

namespace tippick {

/// True when `text` is well-formed UTF-8 (no overlong forms, surrogates or code
/// points above U+10FFFF).
bool IsValidUtf8(const std::string& text);

/// `text` with every control character (C0, DEL, C1: what starts a terminal escape
/// sequence) and every byte that is not part of well-formed UTF-8 written as \xNN
/// (\n, \t, \r as such, and a backslash as \\); other UTF-8 is kept as it is.
std::string PrintableText(const std::string& text);

}  // namespace tippick
