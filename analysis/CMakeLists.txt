# PNG figures drawn in process (PngFigureRenderer): libpng, FreeType, fontconfig (Debian libpng-dev,
# libfreetype-dev, libfontconfig-dev; the font: fonts-dejavu-core).
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(Fontconfig REQUIRED)
forcesync_library(forcesync_analysis DEPS forcesync_simulation nlohmann_json::nlohmann_json
  PRIVATE_DEPS PNG::PNG Freetype::Freetype Fontconfig::Fontconfig)
