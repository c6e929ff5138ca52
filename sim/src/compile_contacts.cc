// Surfaces, surface groups and contacts with their characteristics.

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

std::optional<LoadCharacteristic> Compiler::SurfaceCharacteristic(ElementIndex user, int surface) {
  const ElementIndex se = surface_element_[surface];
  const ElementIndex c = Ref(ix_, se, "CHAR", kRefCharContact | kRefCharLoad);
  if (c == kNoElement) {
    diag_.Error(ix_.Loc(user), ix_.Describe(user) + ": " + ix_.Describe(se) +
                                   " has no CHAR, which its CONTACT_TYPE needs");
    return std::nullopt;
  }
  return Characteristic(user, c);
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
    if (n.name == "CONTACT.MB_FE") {
      diag_.Warning(ix_.Loc(e),
                    ix_.Describe(e) + ": contacts with FE surfaces are not simulated yet");
      continue;
    }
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
    const std::vector<int> masters = SurfaceList(e, "MASTER_SURFACE");
    const std::vector<int> slaves = SurfaceList(e, "SLAVE_SURFACE");
    ct.first_pair = static_cast<int>(model_.contact_pairs.size());
    std::map<int, std::optional<LoadCharacteristic>> char_of;  // surface -> its characteristic
    auto surface_char = [&](int sf) -> const std::optional<LoadCharacteristic>& {
      auto it = char_of.find(sf);
      if (it == char_of.end()) it = char_of.emplace(sf, SurfaceCharacteristic(e, sf)).first;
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
        if (type == "MASTER")
          ch = surface_char(m);
        else if (type == "SLAVE")
          ch = surface_char(sl);
        else if (type == "USER_MID_POINT")
          ch = user;
        else if (surface_char(m) && surface_char(sl))
          ch = Series(e, *surface_char(m), *surface_char(sl));
        if (!ch) continue;
        // Pooled in the model; pairs of one contact with the same table share it.
        p.characteristic = PooledCharacteristic(pooled, std::move(*ch));
        p.hysteresis = model_.nhysteresis++;
        model_.contact_pairs.push_back(std::move(p));
      }
    }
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
