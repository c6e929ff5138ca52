// Facet surfaces: FE_MODEL nodes, shell elements, parts, supports and groups
// (docs/theory/facets.md).

#include "compile_context.h"
#include "manikin/core/table.h"

namespace manikin::sim::compile_detail {

namespace {

// The rows of an FE table element (COORDINATE.CARTESIAN, ELEMENT.TRIAD3 / QUAD4), parsed
// quietly: the checker has reported every malformed row, which is left out here too.
Table FeTable(const DeckIndex& ix, ElementIndex e) {
  const Node& n = *ix.at(e).node;
  int text_line = n.line;
  const std::string text = n.ContentText(text_line);
  Diagnostics quiet;
  return ParseTable(text, *FindTableSpec(n.name), ix.LocAt(ix.at(e).document, text_line), quiet);
}

std::vector<ElementIndex> Children(const DeckIndex& ix, ElementIndex parent,
                                   std::string_view name) {
  std::vector<ElementIndex> out;
  for (ElementIndex c = parent + 1; c < static_cast<ElementIndex>(ix.elements().size()); ++c) {
    if (ix.at(c).parent == parent && ix.at(c).node->name == name) out.push_back(c);
  }
  return out;
}

// The box of nodes [first, first + count) of the group's order, in link coordinates,
// padded by a relative 1e-6 so that the float box holds the double positions.
FeNodeBox BoxOf(const Model& m, const std::vector<int>& nodes, int first, int count) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (int i = first; i < first + count; ++i) {
    lo = lo.cwiseMin(m.fe_nodes[nodes[i]].p_L);
    hi = hi.cwiseMax(m.fe_nodes[nodes[i]].p_L);
  }
  const Eigen::Vector3d pad =
      Eigen::Vector3d::Constant(1e-6 * (1.0 + lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff()));
  return {(lo - pad).cast<float>(), (hi + pad).cast<float>(), first, count};
}

// Splits nodes [first, first + count) at the median of the box's longest axis until a leaf
// holds at most kLeaf; box `at` is written, its children appended as a pair.
constexpr int kLeaf = 8;
void SplitBox(const Model& m, FeGroup& g, int at) {
  const int first = g.boxes[at].first, count = g.boxes[at].count;
  if (count <= kLeaf) return;
  const Eigen::Vector3f extent = g.boxes[at].max - g.boxes[at].min;
  int axis = 0;
  extent.maxCoeff(&axis);
  const auto begin = g.nodes.begin() + first, end = begin + count, mid = begin + count / 2;
  std::nth_element(begin, mid, end,
                   [&](int a, int b) { return m.fe_nodes[a].p_L[axis] < m.fe_nodes[b].p_L[axis]; });
  const int child = static_cast<int>(g.boxes.size());
  g.boxes.push_back(BoxOf(m, g.nodes, first, count / 2));
  g.boxes.push_back(BoxOf(m, g.nodes, first + count / 2, count - count / 2));
  g.boxes[at].first = child;
  g.boxes[at].count = 0;
  SplitBox(m, g, child);
  SplitBox(m, g, child + 1);
}

// Orders a group's nodes by section (supporting link) and builds each section's box tree.
void BuildNodeTrees(const Model& m, FeGroup& g) {
  std::stable_sort(g.nodes.begin(), g.nodes.end(),
                   [&](int a, int b) { return m.fe_nodes[a].link < m.fe_nodes[b].link; });
  for (size_t i = 0; i < g.nodes.size();) {
    size_t j = i;
    while (j < g.nodes.size() && m.fe_nodes[g.nodes[j]].link == m.fe_nodes[g.nodes[i]].link) ++j;
    FeSection sec;
    sec.link = m.fe_nodes[g.nodes[i]].link;
    sec.root = static_cast<int>(g.boxes.size());
    g.boxes.push_back(BoxOf(m, g.nodes, static_cast<int>(i), static_cast<int>(j - i)));
    SplitBox(m, g, sec.root);
    g.sections.push_back(sec);
    i = j;
  }
  for (int nd : g.nodes)
    g.max_half_thickness = std::max(g.max_half_thickness, 0.5 * m.fe_node_thickness[nd]);
}

}  // namespace

// One FE_MODEL's tables as the deck gives them, while it is compiled.
struct FeScratch {
  ElementIndex element = kNoElement;
  FeModel fm;
  std::map<int, int> node_of;        // node ID -> index in the tables below
  std::vector<Eigen::Vector3d> p_W;  // [m] design positions
  std::vector<SourceLoc> node_loc;
  std::vector<int> node_id;
  std::map<int, int> part_of_id;  // PART ID -> Model::fe_parts
  std::map<int, int> element_of;  // element ID -> Model::fe_elements
};

namespace {

// Twice the element's vector area at the design positions: (p2 - p1) x (p3 - p1) for a
// triangle, (p3 - p1) x (p4 - p2) for a quadrilateral (exact for a planar one).
Eigen::Vector3d AreaVector(const FeScratch& x, const FeElement& el) {
  auto at = [&](int i) { return x.p_W[el.node[i] - x.fm.first_node]; };
  return el.nnodes() == 3 ? Eigen::Vector3d((at(1) - at(0)).cross(at(2) - at(0)))
                          : Eigen::Vector3d((at(2) - at(0)).cross(at(3) - at(1)));
}

}  // namespace

void Compiler::FeModels() {
  // Link poses of the design configuration (every joint coordinate zero), in which the
  // deck gives node coordinates, as it gives its joint frames.
  Kinematics design;
  State s;
  s.q = model_.NeutralPositions();
  s.v = Eigen::VectorXd::Zero(model_.nv);
  s.locked.assign(model_.njoint(), false);
  ForwardKinematics(model_, s, design);

  for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) {
    if (ix_.at(e).node->name != "FE_MODEL") continue;
    FeScratch x;
    x.element = e;
    x.fm.path = ix_.Path(e);
    x.fm.first_node = static_cast<int>(model_.fe_nodes.size());
    x.fm.first_element = static_cast<int>(model_.fe_elements.size());
    FeNodes(x);
    FeParts(x);
    FeElements(x);
    FeSupports(x, design);
    fe_model_of_[e] = {static_cast<int>(model_.fe_models.size()), std::move(x.element_of)};
    model_.fe_models.push_back(std::move(x.fm));
  }
  FeGroups();
}

void Compiler::FeNodes(FeScratch& x) {
  // Nodes: ID -> index, with their design positions and the line that gave them.
  for (ElementIndex t : Children(ix_, x.element, "COORDINATE.CARTESIAN")) {
    for (const TableRow& r : FeTable(ix_, t).rows) {
      const int id = static_cast<int>(r.values[0]);
      const SourceLoc loc = ix_.LocAt(ix_.at(t).document, r.line);
      if (!x.node_of.emplace(id, static_cast<int>(x.p_W.size())).second) {
        diag_.Error(loc, ix_.Describe(x.element) + ": node " + std::to_string(id) +
                             " is defined twice (also at line " +
                             std::to_string(x.node_loc[x.node_of[id]].line) + ")");
        continue;
      }
      x.p_W.emplace_back(r.values[1], r.values[2], r.values[3]);
      x.node_loc.push_back(loc);
      x.node_id.push_back(id);
    }
  }
}

void Compiler::FeParts(FeScratch& x) {
  // Parts: their shell thickness; the FE side's contact characteristic is read by the
  // contacts through the part's material.
  for (ElementIndex pe : Children(ix_, x.element, "PART")) {
    FePart part;
    const ElementIndex prop = Ref(ix_, pe, "PROPERTY", kRefProperty);
    if (prop != kNoElement) part.thickness = Number(ix_, prop, "THICK", 0.0);
    const ElementIndex mat = Ref(ix_, pe, "MATERIAL", kRefMaterial);
    if (mat != kNoElement && ix_.at(mat).node->name != "MATERIAL.NULL") {
      diag_.Error(ix_.Loc(pe), ix_.Describe(pe) + ": " + ix_.Describe(mat) +
                                   " is a deformable material; facet surfaces are contact "
                                   "shells of MATERIAL.NULL (deformable FE parts are not "
                                   "simulated yet)");
    }
    part_index_[pe] = static_cast<int>(model_.fe_parts.size());
    fe_part_element_.push_back(pe);
    const double id = Number(ix_, pe, "ID", std::numeric_limits<double>::quiet_NaN());
    if (std::isfinite(id)) x.part_of_id[static_cast<int>(id)] = part_index_[pe];
    model_.fe_parts.push_back(std::move(part));
  }
}

void Compiler::FeElements(FeScratch& x) {
  // Elements: nodes by ID, the part by its ID (the PART column).
  for (const char* kind : {"ELEMENT.TRIAD3", "ELEMENT.QUAD4"}) {
    const int k = std::string_view(kind) == "ELEMENT.TRIAD3" ? 3 : 4;
    for (ElementIndex t : Children(ix_, x.element, kind)) {
      for (const TableRow& r : FeTable(ix_, t).rows) {
        const int id = static_cast<int>(r.values[0]);
        const SourceLoc loc = ix_.LocAt(ix_.at(t).document, r.line);
        const std::string what = ix_.Describe(x.element) + ": element " + std::to_string(id);
        FeElement el;
        bool ok = true;
        for (int i = 0; i < k; ++i) {
          const int nid = static_cast<int>(r.values[2 + i]);
          const auto it = x.node_of.find(nid);
          if (it == x.node_of.end()) {
            diag_.Error(loc, what + " names node " + std::to_string(nid) +
                                 ", which the FE model does not have");
            ok = false;
            continue;
          }
          el.node[i] = x.fm.first_node + it->second;
        }
        const int pid = static_cast<int>(r.values[1]);
        if (const auto it = x.part_of_id.find(pid); it != x.part_of_id.end()) {
          el.part = it->second;
        } else {
          diag_.Error(loc, what + " is in part " + std::to_string(pid) +
                               ", which the FE model has no PART with that ID for");
          ok = false;
        }
        if (!ok) continue;
        // A degenerate element has no normal and no area to carry a stress.
        auto at = [&](int i) { return x.p_W[el.node[i] - x.fm.first_node]; };
        const Eigen::Vector3d n = AreaVector(x, el);
        double edge2 = 0.0;
        for (int i = 0; i < k; ++i)
          edge2 = std::max(edge2, (at((i + 1) % k) - at(i)).squaredNorm());
        if (!(n.norm() > 1e-9 * edge2)) {
          diag_.Error(loc, what + " is degenerate (its nodes are on one line or coincide)");
          continue;
        }
        if (!x.element_of.emplace(id, static_cast<int>(model_.fe_elements.size())).second) {
          diag_.Error(loc, what + " is defined twice");
          continue;
        }
        model_.fe_elements.push_back(el);
      }
    }
  }
  x.fm.nelements = static_cast<int>(model_.fe_elements.size()) - x.fm.first_element;
}

void Compiler::FeSupports(FeScratch& x, const Kinematics& design) {
  const int nnodes = static_cast<int>(x.p_W.size());
  // Supports: each node on exactly one body.
  std::vector<LinkIndex> link(nnodes, -2);  // -2: no support yet
  std::vector<ElementIndex> support_of(nnodes, kNoElement);
  for (ElementIndex se : Children(ix_, x.element, "SUPPORT")) {
    const ElementIndex body = Ref(ix_, se, "BODY", kRefBody);
    const std::optional<AttachedFrame> a = Attach(se, Frame{body});
    if (!a) continue;
    for (double v : Numbers(ix_, se, "NODE_LIST", 0).value_or(std::vector<double>{})) {
      const int nid = static_cast<int>(v);
      const auto it = x.node_of.find(nid);
      if (it == x.node_of.end()) {
        diag_.Error(ix_.Loc(se), ix_.Describe(se) + ": node " + std::to_string(nid) +
                                     " is not a node of " + ix_.Describe(x.element));
        continue;
      }
      if (support_of[it->second] != kNoElement) {
        diag_.Error(ix_.Loc(se), ix_.Describe(se) + ": node " + std::to_string(nid) +
                                     " is already supported by " +
                                     ix_.Describe(support_of[it->second]));
        continue;
      }
      support_of[it->second] = se;
      link[it->second] = a->link;
    }
  }
  for (int i = 0; i < nnodes; ++i) {
    FeNode node;
    if (link[i] == -2) {
      diag_.Error(x.node_loc[i], ix_.Describe(x.element) + ": node " +
                                     std::to_string(x.node_id[i]) +
                                     " has no SUPPORT (facet nodes move with a body; free FE "
                                     "nodes are not simulated yet)");
    } else {
      node.link = link[i];
      if (node.link == kWorld) {
        node.p_L = x.p_W[i];
      } else {
        const SpatialTransform& X = design.X_link_world[node.link];
        node.p_L = X.E * (x.p_W[i] - X.r);
      }
    }
    model_.fe_nodes.push_back(node);
    model_.fe_node_area.push_back(0.0);
    model_.fe_node_thickness.push_back(0.0);
  }
  x.fm.nnodes = nnodes;
  // Each node's share of the area: an element's area over its nodes, equally.
  for (int el = x.fm.first_element; el < x.fm.first_element + x.fm.nelements; ++el) {
    const FeElement& fe = model_.fe_elements[el];
    const int k = fe.nnodes();
    const double area = 0.5 * AreaVector(x, fe).norm();
    for (int i = 0; i < k; ++i) {
      model_.fe_node_area[fe.node[i]] += area / k;
      model_.fe_node_thickness[fe.node[i]] =
          std::max(model_.fe_node_thickness[fe.node[i]], model_.fe_parts[fe.part].thickness);
    }
  }
}

void Compiler::FeGroups() {
  // By parts (or ALL of their FE model) and by element IDs.
  for (ElementIndex g = 0; g < static_cast<ElementIndex>(ix_.elements().size()); ++g) {
    if (ix_.at(g).node->name != "GROUP_FE") continue;
    FeGroup group;
    group.name = std::string(Trim(ix_.at(g).node->Value("NAME")));
    ElementIndex fe = ix_.at(g).parent;
    while (fe != kNoElement && ix_.at(fe).node->name != "FE_MODEL") fe = ix_.at(fe).parent;
    std::set<int> parts;
    if (const Attribute* a = ix_.at(g).node->FindAttribute("PART_LIST")) {
      const std::string list = ix_.SubstituteText(g, a->value, nullptr);  // outlives the views
      for (std::string_view item : SplitWhitespace(list)) {
        if (item == "ALL") {
          for (const auto& [pe, pi] : part_index_) {
            if (ix_.at(pe).parent == fe) parts.insert(pi);
          }
          continue;
        }
        const ElementIndex pe = ix_.Resolve(g, item, kRefPart).element;
        if (const auto it = part_index_.find(pe); it != part_index_.end()) parts.insert(it->second);
      }
    }
    // The schema places GROUP_FE inside an FE_MODEL, and every FE_MODEL is compiled.
    const auto fm_it = fe_model_of_.find(fe);
    MANIKIN_ASSERT(fm_it != fe_model_of_.end(), ix_.Describe(g) + " is not inside an FE_MODEL");
    if (fm_it == fe_model_of_.end()) continue;
    const FeModel& fm = model_.fe_models[fm_it->second.model];
    std::set<int> elements;
    for (int el = fm.first_element; el < fm.first_element + fm.nelements; ++el) {
      if (parts.count(model_.fe_elements[el].part)) elements.insert(el);
    }
    const std::map<int, int>& ids = fm_it->second.element_of;
    for (double v : Numbers(ix_, g, "ELEMENT_LIST", 0).value_or(std::vector<double>{})) {
      const int id = static_cast<int>(v);
      const auto it = ids.find(id);
      if (it == ids.end()) {
        diag_.Error(ix_.Loc(g), ix_.Describe(g) + ": element " + std::to_string(id) +
                                    " is not an element of " + ix_.Describe(fe));
        continue;
      }
      elements.insert(it->second);
    }
    std::set<int> nodes;
    for (int el : elements) {
      const FeElement& x = model_.fe_elements[el];
      for (int i = 0; i < x.nnodes(); ++i) nodes.insert(x.node[i]);
    }
    group.elements.assign(elements.begin(), elements.end());
    group.nodes.assign(nodes.begin(), nodes.end());
    BuildNodeTrees(model_, group);
    fe_group_index_[g] = static_cast<int>(model_.fe_groups.size());
    model_.fe_groups.push_back(std::move(group));
  }
}

std::vector<int> Compiler::FeGroupList(ElementIndex e, std::string_view attr) {
  std::vector<int> out;
  const Attribute* a = ix_.at(e).node->FindAttribute(attr);
  if (!a) return out;
  const std::string list = ix_.SubstituteText(e, a->value, nullptr);  // outlives the views
  for (std::string_view item : SplitWhitespace(list)) {
    const ElementIndex g = ix_.Resolve(e, item, kRefSurface | kRefGroupMb | kRefGroupFe).element;
    if (const auto it = fe_group_index_.find(g); it != fe_group_index_.end())
      out.push_back(it->second);
  }
  return out;
}

bool Compiler::FeContactPairs(ElementIndex e, ElementIndex fc, const std::string& type) {
  const std::vector<int> mb_master = SurfaceList(e, "MASTER_SURFACE");
  const std::vector<int> mb_slave = SurfaceList(e, "SLAVE_SURFACE");
  const std::vector<int> fe_master = FeGroupList(e, "MASTER_SURFACE");
  const std::vector<int> fe_slave = FeGroupList(e, "SLAVE_SURFACE");
  const bool surface_master =
      !mb_master.empty() && fe_master.empty() && mb_slave.empty() && !fe_slave.empty();
  const bool surface_slave =
      mb_master.empty() && !fe_master.empty() && !mb_slave.empty() && fe_slave.empty();
  if (!surface_master && !surface_slave) {
    diag_.Error(ix_.Loc(e), ix_.Describe(e) +
                                ": needs multibody surfaces (or GROUP_MB) on one side and GROUP_FE "
                                "on the other");
    return false;
  }
  const std::vector<int>& surfaces = surface_master ? mb_master : mb_slave;
  const std::vector<int>& groups = surface_master ? fe_slave : fe_master;
  if (type == "COMBINED") {
    diag_.Error(ix_.Loc(fc), ix_.Describe(e) +
                                 ": CONTACT_TYPE=\"COMBINED\" is not simulated for FE contacts "
                                 "yet; give the characteristic as MASTER, SLAVE or USER_MID_POINT");
    return false;
  }
  // The characteristic element the CONTACT_TYPE takes for a surface and a group: the
  // surface's CHAR, the CONTACT_CHAR of the group's material (one for the whole group), or
  // the USER_CHAR.
  auto group_char = [&](int g) -> ElementIndex {
    ElementIndex found = kNoElement, found_part = kNoElement;
    for (int el : model_.fe_groups[g].elements) {
      const ElementIndex pe = fe_part_element_[model_.fe_elements[el].part];
      const ElementIndex mat = Ref(ix_, pe, "MATERIAL", kRefMaterial);
      const ElementIndex c =
          mat == kNoElement ? kNoElement : Ref(ix_, mat, "CONTACT_CHAR", kRefCharContact);
      if (c == kNoElement || (found != kNoElement && c != found)) {
        const std::string why =
            c == kNoElement
                ? ", whose " + ix_.Describe(pe) + " has a material without CONTACT_CHAR"
                : ": " + ix_.Describe(found_part) + " has " + ix_.Describe(found) + " and " +
                      ix_.Describe(pe) + " " + ix_.Describe(c) + " (one group takes one)";
        diag_.Error(ix_.Loc(e), ix_.Describe(e) + ": CONTACT_TYPE=\"" + type + "\" takes the " +
                                    "CONTACT_CHAR of the material of GROUP_FE '" +
                                    model_.fe_groups[g].name + "'" + why);
        return kNoElement;
      }
      if (found == kNoElement) found = c, found_part = pe;
    }
    return found;
  };
  const bool surface_side = (type == "MASTER") == surface_master;
  bool ok = true;
  std::vector<int> pooled;
  int skipped = 0;
  for (int g : groups) {
    const ElementIndex gc = type == "USER_MID_POINT" || surface_side ? kNoElement : group_char(g);
    if (type != "USER_MID_POINT" && !surface_side && gc == kNoElement) {
      ok = false;
      continue;
    }
    for (int sf : surfaces) {
      if (model_.surfaces[sf].kind == SurfaceKind::kCylinder) {
        ++skipped;
        continue;
      }
      ElementIndex c = kNoElement;
      if (type == "USER_MID_POINT") {
        c = Ref(ix_, fc, "USER_CHAR", kRefCharContact | kRefCharLoad);
      } else if (surface_side) {
        c = Ref(ix_, surface_element_[sf], "CHAR", kRefCharContact | kRefCharLoad);
      } else {
        c = gc;
      }
      if (c == kNoElement) {
        diag_.Error(ix_.Loc(e), ix_.Describe(e) + ": CONTACT_TYPE=\"" + type + "\" needs " +
                                    (type == "USER_MID_POINT"
                                         ? std::string("a USER_CHAR")
                                         : "the CHAR of " + ix_.Describe(surface_element_[sf])));
        ok = false;
        continue;
      }
      std::optional<LoadCharacteristic> ch = Characteristic(e, c);
      if (!ch) {
        ok = false;
        continue;
      }
      FeContactPair p;
      p.contact = static_cast<int>(model_.contacts.size());
      p.surface = sf;
      p.group = g;
      p.surface_is_master = surface_master;
      p.stress = ix_.at(c).node->name == "CHARACTERISTIC.CONTACT" &&
                 Choice(ix_, c, "CONTACT_MODEL") == "STRESS";
      p.characteristic = PooledCharacteristic(pooled, std::move(*ch));
      p.first_hysteresis = model_.nhysteresis;
      model_.nhysteresis += static_cast<int>(model_.fe_groups[g].nodes.size());
      model_.fe_contact_pairs.push_back(p);
    }
  }
  if (skipped) {
    diag_.Warning(ix_.Loc(e), ix_.Describe(e) + ": " + std::to_string(skipped) +
                                  (skipped == 1 ? " pair of a cylinder with FE nodes is"
                                                : " pairs of a cylinder with FE nodes are") +
                                  " not evaluated");
  }
  return ok;
}

}  // namespace manikin::sim::compile_detail
