// web_assets.h — the console's page (console/web/: HTML, CSS, JavaScript), compiled into
// the binary: console/CMakeLists.txt turns each file into bytes at configure time, so the
// page needs no build step, no file next to the binary and nothing from the internet.
//
// web_asset("/console.js") -> its bytes and content type; nullopt for any other path.
// "/" is index.html.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cloudrp::console {

struct WebAsset {
  std::string_view bytes;
  const char* content_type;
};

std::optional<WebAsset> web_asset(std::string_view path);

}  // namespace cloudrp::console
