// JSON string literals for the JSON t2mx writes by hand (glTF's JSON chunk, `t2mx inspect
// --json`, the dataset report): one escaping rule everywhere.
#pragma once

#include <string>

namespace t2mx::exporter {

// `s` as a quoted JSON string that every JSON parser accepts (RFC 8259): '"' and '\' are
// backslash-escaped, control bytes (< 0x20) become \u00XX, well-formed UTF-8 is copied as it
// is, and each byte that is not part of well-formed UTF-8 (a file name in Latin-1, a cut
// sequence, an overlong form, a surrogate) becomes U+FFFD. Used for every string in every
// --json output (tests parse those outputs with nlohmann-json).
std::string json_string(const std::string& s);

// `value` as a JSON number with %.*g (`digits` significant digits), or `null` when it is not
// finite (JSON has no NaN or infinity; printf's "nan" would make the document invalid).
std::string json_number(double value, int digits = 6);

}  // namespace t2mx::exporter
