// Surfaces, surface groups and contacts with their characteristics.

#include <filesystem>

#include "compile_context.h"

namespace manikin::sim::compile_detail {

void Compiler::Surfaces() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    if (n.name != "SURFACE.ELLIPSOID" && n.name != "SURFACE.PLANE" && n.name != "SURFACE.CYLINDER")
      continue;
    Surface sf;
    sf.name = std::string(Trim(n.Value("NAME")));
    sf.path = ix_.Path(e);
    sf.loc = ix_.Loc(e);
    std::optional<Frame> f;
    if (n.name == "SURFACE.PLANE") {
      sf.kind = SurfaceKind::kPlane;
      f = Frame{};
      f->body = Ref(ix_, e, "BODY", kRefBody);
      if (n.Has("BODY") && f->body == kNoElement) f.reset();
      const char* names[3] = {"POINT_1", "POINT_2", "POINT_3"};
      for (int k = 0; k < 3; ++k) sf.points_B[k] = Vec3(ix_, e, names[k]);
    } else {
      sf.kind = n.name == "SURFACE.ELLIPSOID" ? SurfaceKind::kEllipsoid : SurfaceKind::kCylinder;
      f = FrameOf(e, "CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF");
      sf.semi_axes = Vec3(ix_, e, "SEMI_AXIS");
      if (sf.kind == SurfaceKind::kEllipsoid) {
        sf.degree = Number(ix_, e, "DEGREE");
      } else {  // RADIUS and LENGTH are required
        sf.radius = Number(ix_, e, "RADIUS", 0.0);
        sf.length = Number(ix_, e, "LENGTH", 0.0);
      }
    }
    if (!f) {
      diag_.Error(sf.loc, ix_.Describe(e) + " cannot be compiled: its body does not resolve");
      continue;
    }
    const std::optional<AttachedFrame> a = Attach(e, *f);
    if (!a) continue;
    sf.frame = *a;
    sf.R_BS = f->R;
    sf.p_BS = f->p;
    for (int k = 0; k < 3; ++k) sf.points[k] = a->R_LF * sf.points_B[k] + a->p_LoFo_L;
    surface_index_[e] = static_cast<int>(model_.surfaces.size());
    surface_element_.push_back(e);
    model_.surfaces.push_back(std::move(sf));
  }
}

void Compiler::SurfaceGroups() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    if (ix_.at(e).node->name != "GROUP_MB") continue;
    std::vector<int> in = SurfaceList(e, "SURFACE_LIST", 0);
    const std::vector<int> ex = SurfaceList(e, "SURFACE_LIST_EXCL", 0);
    std::erase_if(in, [&](int i) { return std::find(ex.begin(), ex.end(), i) != ex.end(); });
    model_.surface_groups.emplace_back(ix_.Path(e), std::move(in));
  }
}

std::vector<int> Compiler::SurfaceList(ElementIndex e, std::string_view attr, int depth) {
  std::vector<int> out;
  const Attribute* a = ix_.at(e).node->FindAttribute(attr);
  if (!a || depth > 16) return out;
  const std::string text = ix_.SubstituteText(e, a->value, nullptr);
  for (std::string_view item : SplitWhitespace(text)) {
    if (item == "ALL") {
      for (int i = 0; i < static_cast<int>(model_.surfaces.size()); ++i) out.push_back(i);
      continue;
    }
    const ElementIndex t = ix_.Resolve(e, item, kRefSurface | kRefGroupMb | kRefGroupFe).element;
    if (t == kNoElement) continue;
    if (const auto it = surface_index_.find(t); it != surface_index_.end()) {
      out.push_back(it->second);
    } else if (ix_.at(t).node->name == "GROUP_MB") {
      std::vector<int> in = SurfaceList(t, "SURFACE_LIST", depth + 1);
      const std::vector<int> ex = SurfaceList(t, "SURFACE_LIST_EXCL", depth + 1);
      for (int i : in) {
        if (std::find(ex.begin(), ex.end(), i) == ex.end()) out.push_back(i);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

// Two characteristics with the same data (the same tables and numbers).
bool SameCharacteristic(const LoadCharacteristic& a, const LoadCharacteristic& b) {
  auto same = [](const std::optional<PiecewiseLinear>& f, const std::optional<PiecewiseLinear>& g) {
    if (!f || !g) return !f && !g;
    const FunctionScale &p = f->scale(), &q = g->scale();
    return f->x() == g->x() && f->y() == g->y() && p.x_scale == q.x_scale &&
           p.y_scale == q.y_scale && p.x_offset == q.x_offset && p.y_offset == q.y_offset;
  };
  return same(a.load_function, b.load_function) && same(a.unload_function, b.unload_function) &&
         a.hysteresis_model == b.hysteresis_model && a.hysteresis_slope == b.hysteresis_slope &&
         a.elastic_limit == b.elastic_limit && a.damping_coefficient == b.damping_coefficient &&
         same(a.damping_velocity_function, b.damping_velocity_function) &&
         same(a.damping_amplification_function, b.damping_amplification_function) &&
         a.friction_load == b.friction_load && a.friction_velocity == b.friction_velocity;
}

}  // namespace

int Compiler::PooledCharacteristic(std::vector<int>& pooled, LoadCharacteristic ch) {
  for (int i : pooled) {
    if (SameCharacteristic(model_.characteristics[i], ch)) return i;
  }
  pooled.push_back(static_cast<int>(model_.characteristics.size()));
  model_.characteristics.push_back(std::move(ch));
  return pooled.back();
}

std::optional<LoadCharacteristic> Compiler::SurfaceCharacteristic(ElementIndex user, int surface,
                                                                  bool& missing) {
  const ElementIndex se = surface_element_[surface];
  const ElementIndex c = Ref(ix_, se, "CHAR", kRefCharContact | kRefCharLoad);
  missing = c == kNoElement;
  if (missing) return std::nullopt;
  return Characteristic(user, c);
}

void Compiler::ReportSurfacesWithoutChar(ElementIndex e, std::string_view side,
                                         const std::string& type, const std::vector<int>& missing) {
  if (missing.empty()) return;
  const Attribute* a = ix_.at(e).node->FindAttribute(side);
  const std::string list = a ? ix_.SubstituteText(e, a->value, nullptr) : std::string();
  std::string names, where;
  for (int sf : missing) {
    const ElementIndex se = surface_element_[sf];
    const SourceLoc loc = ix_.Loc(se);
    names += (names.empty() ? "" : " ") + model_.surfaces[sf].name;
    where += (where.empty() ? "" : ", ") + ix_.Describe(se) + " (" +
             std::filesystem::path(loc.file).filename().string() + ":" + std::to_string(loc.line) +
             ")";
  }
  // The group to take them out of, when the side names one GROUP_MB.
  std::string group;
  if (const std::vector<std::string_view> items = SplitWhitespace(list); items.size() == 1) {
    const ElementIndex g = ix_.Resolve(e, items[0], kRefGroupMb).element;
    if (g != kNoElement && ix_.at(g).node->name == "GROUP_MB") group = ix_.Describe(g);
  }
  const bool one = missing.size() == 1;
  std::string fix = "give " + std::string(one ? "it" : "each") + " a CHAR";
  if (!group.empty()) {
    fix += ", or leave " + std::string(one ? "it" : "them") + " out of the contact with " +
           "SURFACE_LIST_EXCL=\"" + names + "\" in " + group;
  }
  fix += ", or choose another CONTACT_TYPE";
  const std::string takes = type == "MASTER"  ? "takes each pair's characteristic from its master "
                                                "surface"
                            : type == "SLAVE" ? "takes each pair's characteristic from its slave "
                                                "surface"
                                              : "combines the characteristics of both surfaces";
  diag_.Error(ix_.Loc(e), ix_.Describe(e) + ": CONTACT_TYPE=\"" + type + "\" " + takes + ", and " +
                              std::to_string(missing.size()) + " surface" + (one ? "" : "s") +
                              " of " + std::string(side) + "=\"" + list + "\" ha" +
                              (one ? "s" : "ve") + " no CHAR: " + where + "; " + fix);
}

std::optional<LoadCharacteristic> Compiler::Series(ElementIndex user, const LoadCharacteristic& a,
                                                   const LoadCharacteristic& b) {
  if (!a.load_function || !b.load_function) return std::nullopt;
  auto inverse = [](const PiecewiseLinear& f, double F) {
    double lo = 0.0, hi = 1e-3;
    for (int i = 0; i < 80 && f.Evaluate(hi) < F; ++i) hi *= 2;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f.Evaluate(mid) < F ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  std::vector<double> forces = {0.0};
  for (const PiecewiseLinear* f : {&*a.load_function, &*b.load_function}) {
    for (double x : f->x()) {
      const double xs = (x + f->scale().x_offset) * f->scale().x_scale;
      if (xs > 0) forces.push_back(f->Evaluate(xs));
    }
  }
  std::sort(forces.begin(), forces.end());
  forces.erase(std::unique(forces.begin(), forces.end()), forces.end());
  std::vector<double> d, F;
  for (double force : forces) {
    const double x =
        force == 0.0 ? 0.0 : inverse(*a.load_function, force) + inverse(*b.load_function, force);
    if (!d.empty() && !(x > d.back())) continue;
    d.push_back(x);
    F.push_back(force);
  }
  if (d.size() < 2) {
    diag_.Error(ix_.Loc(user), ix_.Describe(user) +
                                   ": CONTACT_TYPE=\"COMBINED\" needs load functions that "
                                   "increase with penetration on both sides");
    return std::nullopt;
  }
  LoadCharacteristic c = a;  // hysteresis and damping of the master side
  c.load_function = PiecewiseLinear(d, F);
  return c;
}

void Compiler::Contacts() {
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    const Node& n = *ix_.at(e).node;
    if (n.name != "CONTACT.MB_MB" && n.name != "CONTACT.MB_FE") continue;
    Contact ct;
    ct.name = std::string(Trim(n.Value("NAME")));
    ct.path = ix_.Path(e);
    ct.loc = ix_.Loc(e);
    ct.friction_coefficient = Number(ix_, e, "FRIC_COEF");
    ct.damping_coefficient = Number(ix_, e, "DAMP_COEF");
    if (const ElementIndex f = Ref(ix_, e, "FRIC_FUNC", kRefFunction); f != kNoElement)
      ct.friction_function = UsedFunction(e, f);
    if (const ElementIndex f = Ref(ix_, e, "DAMP_AMP_FUNC", kRefFunction); f != kNoElement)
      ct.damping_amplification = UsedFunction(e, f);
    ct.correct_initial = Choice(ix_, e, "INITIAL_TYPE") == "CORRECT";
    const std::string bw = Choice(ix_, e, "BOUNDARY_WIDTH");
    if (bw == "INF")
      ct.boundary_width = kInfiniteBoundaryWidth;
    else if (!bw.empty())
      ct.boundary_width = Number(ix_, e, "BOUNDARY_WIDTH", 0.0);
    const ElementIndex fc = ix_.FindChild(e, "CONTACT_FORCE.CHAR");
    const std::string type = fc == kNoElement ? "MASTER" : Choice(ix_, fc, "CONTACT_TYPE");
    if (fc != kNoElement && !ct.friction_function) {
      if (const ElementIndex f = Ref(ix_, fc, "FRIC_FUNC", kRefFunction); f != kNoElement)
        ct.friction_function = UsedFunction(fc, f);
    }
    ct.first_pair = static_cast<int>(model_.contact_pairs.size());
    if (n.name == "CONTACT.MB_FE") {
      // Node to surface, the FE nodes against the multibody surfaces (compile_fe.cc).
      ct.first_fe_pair = static_cast<int>(model_.fe_contact_pairs.size());
      if (!FeContactPairs(e, fc, type)) continue;
      if (ct.correct_initial) {
        diag_.Warning(ix_.Loc(e), ix_.Describe(e) +
                                      ": INITIAL_TYPE=\"CORRECT\" is not applied to FE contacts "
                                      "yet: nodes that start inside a surface are pushed out from "
                                      "the first step");
      }
      ct.nfe_pairs = static_cast<int>(model_.fe_contact_pairs.size()) - ct.first_fe_pair;
      contact_index_[e] = static_cast<int>(model_.contacts.size());
      model_.contacts.push_back(std::move(ct));
      continue;
    }
    const std::vector<int> masters = SurfaceList(e, "MASTER_SURFACE");
    const std::vector<int> slaves = SurfaceList(e, "SLAVE_SURFACE");
    std::map<int, std::optional<LoadCharacteristic>> char_of;  // surface -> its characteristic
    // The surfaces of each side whose CHAR the CONTACT_TYPE needs and that have none.
    std::vector<int> master_missing, slave_missing;
    auto surface_char =
        [&](int sf, std::vector<int>& missing_of_side) -> const std::optional<LoadCharacteristic>& {
      auto it = char_of.find(sf);
      if (it == char_of.end()) {
        bool missing = false;
        it = char_of.emplace(sf, SurfaceCharacteristic(e, sf, missing)).first;
        if (missing) missing_of_side.push_back(sf);
      }
      return it->second;
    };
    std::optional<LoadCharacteristic> user;
    if (type == "USER_MID_POINT") {
      user = Characteristic(e, Ref(ix_, fc, "USER_CHAR", kRefCharContact | kRefCharLoad));
      if (!user) {
        diag_.Error(ix_.Loc(fc),
                    ix_.Describe(e) + ": CONTACT_TYPE=\"USER_MID_POINT\" needs a USER_CHAR");
        continue;
      }
    }
    // The contact's characteristics already in Model::characteristics.
    std::vector<int> pooled;
    int skipped = 0;
    for (int m : masters) {
      for (int sl : slaves) {
        const Surface& sm = model_.surfaces[m];
        const Surface& ss = model_.surfaces[sl];
        if (m == sl || (sm.frame.link == ss.frame.link && sm.frame.body == ss.frame.body)) continue;
        const bool me = sm.kind == SurfaceKind::kEllipsoid, se = ss.kind == SurfaceKind::kEllipsoid;
        if (!me && !se) {
          ++skipped;
          continue;
        }
        ContactPair p;
        p.contact = static_cast<int>(model_.contacts.size());
        p.a_is_master = me;
        p.surface_a = me ? m : sl;
        p.surface_b = me ? sl : m;
        std::optional<LoadCharacteristic> ch;
        if (type == "MASTER") {
          ch = surface_char(m, master_missing);
        } else if (type == "SLAVE") {
          ch = surface_char(sl, slave_missing);
        } else if (type == "USER_MID_POINT") {
          ch = user;
        } else {
          const std::optional<LoadCharacteristic>& cm = surface_char(m, master_missing);
          const std::optional<LoadCharacteristic>& cs = surface_char(sl, slave_missing);
          if (cm && cs) ch = Series(e, *cm, *cs);
        }
        if (!ch) continue;
        // Pooled in the model; pairs of one contact with the same table share it.
        p.characteristic = PooledCharacteristic(pooled, std::move(*ch));
        p.hysteresis = model_.nhysteresis++;
        model_.contact_pairs.push_back(std::move(p));
      }
    }
    std::sort(master_missing.begin(), master_missing.end());
    std::sort(slave_missing.begin(), slave_missing.end());
    ReportSurfacesWithoutChar(e, "MASTER_SURFACE", type, master_missing);
    ReportSurfacesWithoutChar(e, "SLAVE_SURFACE", type, slave_missing);
    if (skipped) {
      diag_.Warning(ix_.Loc(e),
                    ix_.Describe(e) + ": " + std::to_string(skipped) +
                        " pairs without an ellipsoid (plane or cylinder against plane or cylinder) "
                        "are not evaluated");
    }
    ct.npairs = static_cast<int>(model_.contact_pairs.size()) - ct.first_pair;
    contact_index_[e] = static_cast<int>(model_.contacts.size());
    model_.contacts.push_back(std::move(ct));
  }
}

}  // namespace manikin::sim::compile_detail
