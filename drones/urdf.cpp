#include "drones/urdf.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "config/assets.hpp"
#include "config/yaml_map.hpp"

namespace dronesim {

namespace {

constexpr std::size_t kMaxLinks = 1000;  ///< a quadrotor's URDF has a handful of links
/// gym-pybullet-drones' rotor speeds are RPM: per RPM^2 -> per (rad/s)^2.
constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);

/// urdfdom reports through console_bridge; its first error becomes our one line, not stderr's.
class CaptureErrors : public console_bridge::OutputHandler {
 public:
  CaptureErrors() { console_bridge::useOutputHandler(this); }
  ~CaptureErrors() override { console_bridge::restorePreviousOutputHandler(); }
  CaptureErrors(const CaptureErrors&) = delete;
  CaptureErrors& operator=(const CaptureErrors&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
  }
  std::string first;
};

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const TiXmlNode* at, const std::string& field, const std::string& what) const {
    throw InputError(path_, at ? std::max(1, at->Row()) : 1, at ? std::max(1, at->Column()) : 1, field, what);
  }

  /// The <TAG name="NAME"> child of <robot> (for error positions).
  const TiXmlElement* named(const TiXmlElement* robot, const char* tag, const std::string& name) const {
    for (const TiXmlElement* e = robot->FirstChildElement(tag); e; e = e->NextSiblingElement(tag)) {
      const char* n = e->Attribute("name");
      if (n && name == n) return e;
    }
    return robot;
  }

  /// A finite number from text, or a failure at `at`.
  double number(const TiXmlNode* at, const std::string& field, const char* text) const {
    if (!text) fail(at, field, "required value is missing");
    std::string s(text);
    s.erase(0, s.find_first_not_of(" \t\r\n"));
    s.erase(s.find_last_not_of(" \t\r\n") + 1);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || errno == ERANGE) fail(at, field, "not a number: '" + s.substr(0, 40) + "'");
    return v;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

/// Each link's pose in the root link's frame, every joint at its zero position.
void link_poses(const urdf::ModelInterface& model, const urdf::Link& link, const Eigen::Isometry3d& T,
                std::map<std::string, Eigen::Isometry3d>& out) {
  out[link.name] = T;
  for (const urdf::JointSharedPtr& j : link.child_joints) {
    const urdf::LinkConstSharedPtr child = model.getLink(j->child_link_name);
    if (child && !out.count(child->name)) link_poses(model, *child, T * to_isometry(j->parent_to_joint_origin_transform), out);
  }
}

/// The radius of a link's first cylinder (collision, else visual), or 0.
double cylinder_radius(const urdf::Link& link) {
  for (const urdf::GeometrySharedPtr& g : {link.collision ? link.collision->geometry : nullptr, link.visual ? link.visual->geometry : nullptr}) {
    if (g && g->type == urdf::Geometry::CYLINDER) return static_cast<const urdf::Cylinder&>(*g).radius;
  }
  return 0.0;
}

struct Rotor {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< root frame, m (before the COM shift)
  double spin = 1.0;
};

/// A gazebo motor-model plugin's child element, as a number.
double plugin_value(const Reader& r, const TiXmlElement* plugin, const char* tag, int index) {
  const TiXmlElement* e = plugin->FirstChildElement(tag);
  if (!e) r.fail(plugin, std::string("rotors[") + std::to_string(index) + "]." + tag, "required element is missing");
  return r.number(e, std::string("rotors[") + std::to_string(index) + "]." + tag, e->GetText());
}

void collect_plugins(const TiXmlElement* at, std::vector<const TiXmlElement*>& out) {
  for (const TiXmlElement* e = at->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (e->ValueStr() == "plugin") {
      const char* file = e->Attribute("filename");
      if (file && std::string(file).find("motor_model") != std::string::npos) out.push_back(e);
    }
    collect_plugins(e, out);
  }
}

/// The Crazyflie's tuned controller, scaled to this airframe per unit mass and inertia.
ctrl::ControllerConfig scaled_controller(const QuadrotorModel& q, const std::string& near) {
  const std::string reference = find_asset("drones/crazyflie.yaml", near);
  if (reference.empty()) return q.controller;
  const QuadrotorModel cf = load_model(reference);
  ctrl::ControllerConfig c = cf.controller;
  const double m = q.mass / cf.mass;
  const Eigen::Vector3d J = q.inertia.cwiseQuotient(cf.inertia);
  c.position.kp *= m;
  c.position.ki *= m;
  c.position.kd *= m;
  c.position.i_limit *= m;
  c.attitude_gains.k_R = c.attitude_gains.k_R.cwiseProduct(J);
  c.attitude_gains.k_w = c.attitude_gains.k_w.cwiseProduct(J);
  // Bryson's input weights are 1 / u_max^2: the tolerated thrust and torques scale likewise.
  c.lqr.r[0] /= m * m;
  for (int k = 0; k < 3; ++k) c.lqr.r[k + 1] /= J[k] * J[k];
  return c;
}

}  // namespace

QuadrotorModel load_urdf_model(const std::string& path) {
  namespace fs = std::filesystem;
  const Reader r(path);
  check_input_file(path, kMaxInputBytes);  // not a device or pipe, not over the limit
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 1, 1, "model", "cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();

  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) throw InputError(path, std::max(1, doc.ErrorRow()), std::max(1, doc.ErrorCol()), "urdf", doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || robot->ValueStr() != "robot") r.fail(robot, "urdf", "the root element must be <robot>");
  std::size_t links = 0;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) ++links;
  if (links > kMaxLinks) r.fail(robot, "urdf", "more than 1000 links: not a quadrotor");

  urdf::ModelInterfaceSharedPtr model;
  {
    CaptureErrors errors;
    model = urdf::parseURDF(xml);
    if (!model) r.fail(robot, "urdf", "urdfdom refused it: " + (errors.first.empty() ? std::string("no reason given") : errors.first));
  }
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) r.fail(robot, "urdf", "no root link");
  std::map<std::string, Eigen::Isometry3d> pose;
  link_poses(*model, *root, Eigen::Isometry3d::Identity(), pose);

  QuadrotorModel q;
  q.file = path;
  q.name = fs::path(path).stem().string();

  // Mass and inertia: every link's, about the common centre of mass, in the root frame.
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& [name, T] : pose) {
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link->inertial) continue;
    const double m = link->inertial->mass;
    if (!(m >= 0.0) || !std::isfinite(m)) r.fail(r.named(robot, "link", name), "links." + name + ".inertial.mass", "must not be negative");
    mass += m;
    moment += m * (T * to_isometry(link->inertial->origin)).translation();
  }
  const TiXmlElement* base = r.named(robot, "link", root->name);
  if (!(mass > 0.0)) r.fail(base, "mass", "the links' inertials give no mass");
  const Eigen::Vector3d com = moment / mass;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const auto& [name, T] : pose) {
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link->inertial) continue;
    const urdf::Inertial& in_l = *link->inertial;
    Eigen::Matrix3d local;
    local << in_l.ixx, in_l.ixy, in_l.ixz, in_l.ixy, in_l.iyy, in_l.iyz, in_l.ixz, in_l.iyz, in_l.izz;
    if (!local.allFinite()) r.fail(r.named(robot, "link", name), "links." + name + ".inertial.inertia", "not finite");
    const Eigen::Isometry3d Ti = T * to_isometry(in_l.origin);
    const Eigen::Vector3d d = Ti.translation() - com;
    // Rotated into the root frame, then moved to the common centre (parallel axes).
    I += Ti.linear() * local * Ti.linear().transpose() + in_l.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  q.mass = mass;
  q.inertia = I.diagonal();
  const double products = std::max({std::abs(I(0, 1)), std::abs(I(0, 2)), std::abs(I(1, 2))});
  if (products > 0.01 * q.inertia.maxCoeff()) {
    r.fail(base, "inertia",
           "products of inertia up to " + ctrl::format_number(products) +
               " kg*m^2, over 1 % of the largest moment: the body axes must be the principal axes");
  }

  // Rotors: RotorS motor plugins, else gym-pybullet-drones' properties.
  std::vector<Rotor> rotors;
  std::vector<const TiXmlElement*> plugins;
  collect_plugins(robot, plugins);
  const TiXmlElement* props = robot->FirstChildElement("properties");
  if (!plugins.empty()) {
    if (plugins.size() != 4) r.fail(plugins[0], "rotors", "found " + std::to_string(plugins.size()) + " motor plugins; a quadrotor has 4");
    std::vector<std::pair<double, const TiXmlElement*>> ordered;
    for (std::size_t i = 0; i < plugins.size(); ++i) {
      const TiXmlElement* n = plugins[i]->FirstChildElement("motorNumber");
      ordered.push_back({n ? r.number(n, "rotors.motorNumber", n->GetText()) : static_cast<double>(i), plugins[i]});
    }
    std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    double c_f = 0.0, moment_constant = 0.0, tau = 0.0, w_max = 0.0, j_r = 0.0, radius = 0.0;
    for (int i = 0; i < 4; ++i) {
      const TiXmlElement* p = ordered[i].second;
      const std::string field = "rotors[" + std::to_string(i) + "]";
      const TiXmlElement* joint_e = p->FirstChildElement("jointName");
      if (!joint_e || !joint_e->GetText()) r.fail(p, field + ".jointName", "required element is missing");
      const urdf::JointConstSharedPtr joint = model->getJoint(joint_e->GetText());
      if (!joint) r.fail(joint_e, field + ".jointName", std::string("no joint '") + joint_e->GetText() + "'");
      const Eigen::Isometry3d& T = pose.at(joint->child_link_name);
      const Eigen::Vector3d axis = T.linear() * Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!(std::abs(axis.normalized().z()) > 0.999)) r.fail(joint_e, field + ".jointName", "the rotor's axis is not along the body's z axis");
      const TiXmlElement* dir = p->FirstChildElement("turningDirection");
      const std::string turning = dir && dir->GetText() ? dir->GetText() : "";
      if (turning != "ccw" && turning != "cw") r.fail(dir ? dir : p, field + ".turningDirection", "must be ccw or cw");
      // RotorS: the drag torque on the body is -turning_direction * moment_constant * thrust.
      rotors.push_back({T.translation(), turning == "ccw" ? -1.0 : 1.0});
      const double ci = plugin_value(r, p, "motorConstant", i);
      const double mi = plugin_value(r, p, "momentConstant", i);
      const double wi = plugin_value(r, p, "maxRotVelocity", i);
      const double up = plugin_value(r, p, "timeConstantUp", i);
      const double down = plugin_value(r, p, "timeConstantDown", i);
      if (i > 0 && (ci != c_f || mi != moment_constant || wi != w_max)) {
        r.fail(p, field, "the rotors differ (motorConstant, momentConstant, maxRotVelocity): dronesim's rotors are alike");
      }
      c_f = ci;
      moment_constant = mi;
      w_max = wi;
      tau += 0.25 * 0.5 * (up + down);
      const urdf::LinkConstSharedPtr rotor_link = model->getLink(joint->child_link_name);
      if (rotor_link->inertial) j_r += 0.25 * rotor_link->inertial->izz;
      radius = std::max(radius, cylinder_radius(*rotor_link));
    }
    q.c_f = c_f;
    q.c_d = moment_constant * c_f;
    q.w_max = w_max;
    q.motor_tau = tau;
    q.rotor_inertia = j_r;
    if (radius > 0.0) {
      q.prop_radius = radius;
      q.ground_effect = true;
    }
  } else if (props) {
    auto prop = [&](const char* name) { return r.number(props, std::string("properties.") + name, props->Attribute(name)); };
    auto optional = [&](const char* name, double fallback) { return props->Attribute(name) ? prop(name) : fallback; };
    const double arm = prop("arm");
    const double kf = prop("kf");
    const double km = prop("km");
    const double t2w = prop("thrust2weight");
    if (!(kf > 0.0)) r.fail(props, "properties.kf", "must be positive");
    if (!(km > 0.0)) r.fail(props, "properties.km", "must be positive");
    if (!(arm > 0.0)) r.fail(props, "properties.arm", "must be positive");
    if (!(t2w > 1.0)) r.fail(props, "properties.thrust2weight", "must exceed 1 (the rotors must lift the vehicle)");
    q.c_f = kf * kRpmPerRadS * kRpmPerRadS;
    q.c_d = km * kRpmPerRadS * kRpmPerRadS;
    q.w_max = std::sqrt(t2w * mass * ctrl::kDefaultGravity / (4.0 * q.c_f));
    q.motor_tau = 0.0;  // gym-pybullet-drones applies the commanded RPM at once
    if (props->Attribute("prop_radius")) {
      q.prop_radius = prop("prop_radius");
      q.ground_effect = true;
    } else {
      q.prop_radius = std::min(q.prop_radius, 0.5 * arm);
    }
    const double xy = optional("drag_coeff_xy", 0.0), z = optional("drag_coeff_z", 0.0);
    q.drag_rotor = Eigen::Vector3d(xy, xy, z);  // N per (rad/s * m/s), times the sum of rotor speeds, as ours
    const Eigen::Vector4d spins(-1, 1, -1, 1);  // its z torque: -w0^2 + w1^2 - w2^2 + w3^2
    bool from_links = true;
    for (int i = 0; i < 4; ++i) {
      const std::string name = "prop" + std::to_string(i) + "_link";
      const urdf::LinkConstSharedPtr link = model->getLink(name);
      if (!link || !pose.count(name)) {
        from_links = false;
        break;
      }
      const Eigen::Isometry3d T = link->inertial ? pose.at(name) * to_isometry(link->inertial->origin) : pose.at(name);
      rotors.push_back({T.translation(), spins[i]});
    }
    if (!from_links) {
      rotors.clear();
      const char* layout = props->Attribute("layout");
      const bool plus = layout ? std::string(layout) == "+" : q.name == "cf2p";
      if (layout && std::string(layout) != "+" && std::string(layout) != "x") r.fail(props, "properties.layout", "must be x or +");
      const double a = plus ? arm : arm / std::numbers::sqrt2;
      const double xy_plus[4][2] = {{a, 0}, {0, a}, {-a, 0}, {0, -a}};
      const double xy_x[4][2] = {{a, a}, {-a, a}, {-a, -a}, {a, -a}};
      for (int i = 0; i < 4; ++i) {
        const double* p = plus ? xy_plus[i] : xy_x[i];
        rotors.push_back({com + Eigen::Vector3d(p[0], p[1], 0.0), spins[i]});
      }
    }
  } else {
    r.fail(robot, "rotors", "neither gym-pybullet-drones' <properties> nor RotorS' motor-model plugins: no rotors to fly with");
  }
  for (int i = 0; i < 4; ++i) {
    q.rotor_positions.col(i) = rotors[i].position - com;
    q.spins[i] = rotors[i].spin;
  }

  // The collision box: the base link's shape, centred on the body.
  if (root->collision && root->collision->geometry) {
    const urdf::Geometry& g = *root->collision->geometry;
    if (g.type == urdf::Geometry::BOX) {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(g).dim;
      q.collision_half_extents = 0.5 * Eigen::Vector3d(d.x, d.y, d.z);
    } else if (g.type == urdf::Geometry::CYLINDER) {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      q.collision_half_extents = Eigen::Vector3d(c.radius, c.radius, 0.5 * c.length);
    } else if (g.type == urdf::Geometry::SPHERE) {
      q.collision_half_extents = Eigen::Vector3d::Constant(static_cast<const urdf::Sphere&>(g).radius);
    }
  } else {
    const double reach = q.arm_length() + q.prop_radius;
    q.collision_half_extents = Eigen::Vector3d(reach, reach, 0.25 * q.arm_length());
  }

  // Visual meshes (drawn through assimp where the scene loads), in the body frame.
  const fs::path here = fs::absolute(path).parent_path();
  for (const auto& [name, T] : pose) {
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    std::vector<urdf::VisualSharedPtr> visuals = link->visual_array;
    if (visuals.empty() && link->visual) visuals.push_back(link->visual);
    for (const urdf::VisualSharedPtr& v : visuals) {
      if (!v || !v->geometry || v->geometry->type != urdf::Geometry::MESH) continue;  // boxes and cylinders: not drawn
      const auto& mesh = static_cast<const urdf::Mesh&>(*v->geometry);
      std::string file = mesh.filename;
      if (file.rfind("file://", 0) == 0) file = file.substr(7);
      std::vector<fs::path> tries;
      if (file.rfind("package://", 0) == 0) {
        // package://PKG/REST: beside the URDF, or one folder up (a package's urdf/ and meshes/).
        const std::string rest = file.substr(file.find('/', 10) == std::string::npos ? file.size() : file.find('/', 10) + 1);
        tries = {here / rest, here.parent_path() / rest};
      } else {
        tries = {fs::path(file).is_absolute() ? fs::path(file) : here / file};
      }
      const auto found = std::find_if(tries.begin(), tries.end(), [](const fs::path& p) {
        std::error_code e;
        return fs::is_regular_file(p, e);
      });
      if (found == tries.end()) r.fail(r.named(robot, "link", name), "links." + name + ".visual", "mesh '" + mesh.filename + "' not found");
      ModelVisual mv;
      mv.file = found->lexically_normal().string();
      mv.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      mv.pose = T * to_isometry(v->origin);
      mv.pose.translation() -= com;
      if (v->material && v->material->color.a > 0.0f) {
        mv.colour = Eigen::Vector3d(v->material->color.r, v->material->color.g, v->material->color.b);
        mv.coloured = true;
      }
      q.visuals.push_back(mv);
    }
  }

  const TiXmlElement* where = props ? props : (plugins.empty() ? robot : plugins[0]);
  check_model(q, [&](std::string_view field, const std::string& what) {
    r.fail(field == "mass" || field == "inertia" ? base : where, std::string(field), what);
  });
  q.controller = scaled_controller(q, path);
  return q;
}

}  // namespace dronesim
