#pragma once
// JSON as Strata's own files use it (scenes, sidecars): one value and nothing after it, and no key
// twice in one object. nlohmann::json keeps the last of two equal keys without a word, so a setting
// written twice would silently lose its first value; and it stops reading at a NUL byte, so whatever
// followed one was never looked at.
//
// Thread-safe. Errors are InputError (scene.hpp), one line naming `name`.
#include <string>

#include <nlohmann/json.hpp>

namespace strata {

// Parses `text`. Throws InputError "<name>: invalid JSON: ..." for a syntax error, a NUL byte or bytes
// after the value, and "<name>: <key path>: appears twice in one object" for a duplicate key
// ("image.width", "transfer_function.points[2]" style paths).
nlohmann::json parse_strict_json(const std::string& text, const std::string& name);

}  // namespace strata
