// The output section of sky scenarios and lab rigs (scenarios/sections.h).
#include "scenarios/sections.h"

namespace starsim::scenarios {

void ParseOutput(Section s, OutputSpec* o, OutputOf kind) {
  const bool lab = kind == OutputOf::kLabRig;
  o->prefix = s.String("prefix", o->prefix);
  if (o->prefix.find('/') != std::string::npos) {
    throw InputError(s.file(), "output.prefix", "must not contain '/'", o->prefix, "a file-name prefix");
  }
  if (s.Has("formats")) {
    std::vector<std::string> accepted = {"fits", "exr", "png16", "preview", "truth"};
    if (lab) accepted.push_back("projector");
    const auto formats = s.StringList("formats", accepted);
    o->fits = o->exr = o->png16 = o->preview = o->truth = o->projector = false;
    for (const auto& f : formats) {
      o->fits |= f == "fits";
      o->exr |= f == "exr";
      o->png16 |= f == "png16";
      o->preview |= f == "preview";
      o->truth |= f == "truth";
      o->projector |= f == "projector";
    }
  }
  if (lab) {
    s.RejectUnknown({"prefix", "formats"});
    return;
  }
  o->preview_markers = s.Choice("preview_markers", "true", {"true", "false"}) == "true";
  s.RejectUnknown({"prefix", "formats", "preview_markers"});
}

}  // namespace starsim::scenarios
