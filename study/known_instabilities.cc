#include "study/known_instabilities.h"

namespace forcesync::study {

nlohmann::json KnownInstability::ToJson() const {
  return {{"id", id}, {"message", message}, {"reference", reference}};
}

}  // namespace forcesync::study
