#include "diagrams/rig_config.h"

#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>

#include "config/value_text.h"
#include "control/intention_law_registry.h"

namespace forcesync::diagrams {

using config::FormatNumber;
using config::Require;

std::string RigConfig::DurationSource() const {
  return loop.duration > 0 ? "run.duration" : "run.duration = 0: the scenario's default";
}

bool RigConfig::PeriodicIntention() const {
  return loop.scenario != Scenario::kPointToPoint && loop.intention_csv.empty();
}

std::vector<std::pair<std::string, double>> RigConfig::Clocks() const {
  return {{"controller.period", loop.controller_period}};
}

bool RigConfig::ModifiedLaws() const {
  control::IntentionLawOptions paper;
  const control::IntentionLawOptions& o = loop.law_options;
  return o.c_h_law != paper.c_h_law || !o.IsPaper();
}

const control::IntentionLaw& RigConfig::law() const {
  return control::IntentionLawRegistry::Global().Get(loop.law);
}

control::LawContext RigConfig::LawContextOf() const {
  control::LawContext c;
  c.period = loop.controller_period;
  c.initial.x_h_hat = StartPosition();
  c.intention_period = IntentionPeriod();
  c.intention_period_source = IntentionPeriodSource();
  c.periodic_intention = PeriodicIntention();
  c.options = loop.law_options;
  c.parameters = &loop.laws;
  return c;
}

config::KeyAssignment RigConfig::SetValue(std::string_view key, std::string_view value) {
  return Keys().Set(*this, key, value);
}

bool RigConfig::KeyInEffect(std::string_view key) const { return Keys().InEffect(*this, key); }

std::vector<config::KeyInfo> RigConfig::KeyInfos() const { return Keys().Infos(*this); }

std::vector<std::string> RigConfig::ChangedKeys() const {
  const std::unique_ptr<RigConfig> defaults = Defaults();
  const auto now = KeyInfos();
  const auto then = defaults->KeyInfos();
  std::vector<std::string> out;
  for (size_t i = 0; i < now.size() && i < then.size(); ++i)
    if (now[i].value != then[i].value) out.push_back(now[i].key + "=" + now[i].value);
  return out;
}

void RigConfig::Validate() const {
  Keys().CheckRanges(*this);
  const control::IntentionLaw& l = law();  // an unknown run.controller is refused here
  if (l.validate) l.validate(LawContextOf());
  try {
    loop.law_options.Validate("the intention laws");
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
  try {
    loop.settings.Validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("integrator: ") + e.what());
  }
  ValidateRig();
}

struct KeyTableCache::Built {
  unsigned version;
  config::KeyTable<RigConfig> table;
};

const config::KeyTable<RigConfig>& KeyTableCache::Get() {
  static std::mutex mutex;  // one for every rig's cache: tables are rebuilt rarely
  static std::deque<Built> all;
  const unsigned version = control::IntentionLawRegistry::Global().version();
  std::lock_guard<std::mutex> guard(mutex);
  if (built_ == nullptr || built_->version != version) {
    all.push_back({version, build_()});
    built_ = &all.back();
  }
  return built_->table;
}

}  // namespace forcesync::diagrams
