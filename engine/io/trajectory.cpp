// HDF5 trajectories (see trajectory.hpp).
#include "io/trajectory.hpp"
#include "io/atomic_file.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "io/hdf5_util.hpp"

namespace settler::io {

namespace fs = std::filesystem;
using body::Vec3;

Trajectory::Trajectory(std::vector<std::string> names) : names_(std::move(names)) {
  std::set<std::string> seen;
  for (const auto& n : names_) {
    const bool ok = !n.empty() && std::all_of(n.begin(), n.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!ok)
      throw std::invalid_argument(
          fmt::format("bodies.name: '{}' (allowed: letters, digits, '_' and '-', not empty)", n));
    if (!seen.insert(n).second)
      throw std::invalid_argument(fmt::format("bodies.name: '{}' is used twice", n));
  }
  rows_.resize(names_.size());
}

void Trajectory::record(std::int64_t step, double time, const std::vector<body::RigidBody>& bodies,
                        const std::vector<body::Wrench>& hydro,
                        const contact::ContactModel* contacts) {
  if (bodies.size() != names_.size())
    throw std::logic_error("Trajectory::record: body count differs from the names");
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    BodyRow r;
    r.step = step;
    r.time = time;
    r.pose = bodies[b].pose();
    if (b < hydro.size()) r.hydro = hydro[b];
    if (contacts && b < contacts->lubrication_on().size()) {
      r.lubrication = contacts->lubrication_on()[b];
      r.contact = contacts->contact_on()[b];
    }
    rows_[b].push_back(r);
  }
  if (contacts)
    for (const auto& rec : contacts->records()) interactions_.push_back({step, rec});
}

void add_to_episodes(std::vector<ContactEpisode>& episodes, const contact::InteractionRecord& rec,
                     std::int64_t step, std::int64_t join_within) {
  const double force = (rec.lubrication + rec.contact).norm();
  if (!rec.in_range && !rec.touching) return;
  ContactEpisode* open = nullptr;
  for (auto it = episodes.rbegin(); it != episodes.rend(); ++it)
    if (it->a == rec.a && it->b == rec.b) {
      if (it->last >= step - join_within) open = &*it;
      break;
    }
  if (!open) {
    episodes.push_back({rec.a, rec.b, step, step, rec.gap, force, rec.touching});
    return;
  }
  open->last = step;
  open->min_gap = std::min(open->min_gap, rec.gap);
  open->peak_force = std::max(open->peak_force, force);
  open->solid = open->solid || rec.touching;
}

void Trajectory::log_contacts(std::int64_t step, const contact::ContactModel* contacts) {
  if (!contacts) return;
  for (const auto& rec : contacts->records()) add_to_episodes(episodes_, rec, step, 1);
}

void Trajectory::truncate_after(std::int64_t step) {
  for (auto& rows : rows_)
    rows.erase(
        std::remove_if(rows.begin(), rows.end(), [&](const BodyRow& r) { return r.step > step; }),
        rows.end());
  interactions_.erase(std::remove_if(interactions_.begin(), interactions_.end(),
                                     [&](const InteractionRow& r) { return r.step > step; }),
                      interactions_.end());
  episodes_.erase(std::remove_if(episodes_.begin(), episodes_.end(),
                                 [&](const ContactEpisode& e) { return e.first > step; }),
                  episodes_.end());
  for (auto& e : episodes_) e.last = std::min(e.last, step);
}

namespace {

template <class Row, class Get>
std::vector<double> column(const std::vector<Row>& rows, int width, Get get) {
  std::vector<double> out;
  out.reserve(rows.size() * width);
  for (const auto& r : rows) {
    const auto v = get(r);
    for (int k = 0; k < width; ++k) out.push_back(v[k]);
  }
  return out;
}

void put(hid_t file, const fs::path& path, const std::string& name, std::size_t n, int width,
         const std::vector<double>& data) {
  std::vector<hsize_t> dims{hsize_t(n)};
  if (width > 1) dims.push_back(hsize_t(width));
  h5::write_dataset(file, path, name, dims, data.data(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

std::array<double, 3> a3(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
Vec3 v3(const std::vector<double>& d, std::size_t i) {
  return Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
}

}  // namespace

void Trajectory::write(const fs::path& path) const {
  const h5::Quiet quiet;
  io::write_atomically(path, [&](const fs::path& tmp) {
    h5::Handle file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    if (file.id < 0) throw std::runtime_error(fmt::format("HDF5: cannot create {}", tmp.string()));
    for (std::size_t b = 0; b < names_.size(); ++b) {
      const auto& rows = rows_[b];
      const std::string g = "/bodies/" + names_[b] + "/";
      const std::size_t n = rows.size();
      std::vector<std::int64_t> steps;
      for (const auto& r : rows) steps.push_back(r.step);
      std::vector<hsize_t> dims{hsize_t(n)};
      h5::write_dataset(file.id, tmp, g + "step", dims, steps.data(), H5T_STD_I64LE,
                        H5T_NATIVE_INT64);
      put(file.id, tmp, g + "time", n, 1,
          column(rows, 1, [](const BodyRow& r) { return std::array<double, 1>{r.time}; }));
      auto vec = [&](const char* name, auto get) {
        put(file.id, tmp, g + name, n, 3, column(rows, 3, get));
      };
      vec("position", [](const BodyRow& r) { return a3(r.pose.position); });
      vec("velocity", [](const BodyRow& r) { return a3(r.pose.velocity); });
      vec("angular_velocity", [](const BodyRow& r) { return a3(r.pose.angular_velocity); });
      vec("hydro_force", [](const BodyRow& r) { return a3(r.hydro.force); });
      vec("hydro_torque", [](const BodyRow& r) { return a3(r.hydro.torque); });
      vec("lubrication_force", [](const BodyRow& r) { return a3(r.lubrication.force); });
      vec("lubrication_torque", [](const BodyRow& r) { return a3(r.lubrication.torque); });
      vec("contact_force", [](const BodyRow& r) { return a3(r.contact.force); });
      vec("contact_torque", [](const BodyRow& r) { return a3(r.contact.torque); });
      put(file.id, tmp, g + "orientation", n, 4, column(rows, 4, [](const BodyRow& r) {
            const auto& q = r.pose.orientation;
            return std::array<double, 4>{q.w(), q.x(), q.y(), q.z()};
          }));
      // The body's index, which the interactions refer to (groups are listed by name).
      h5::Handle group{H5Gopen2(file.id, ("/bodies/" + names_[b]).c_str(), H5P_DEFAULT), H5Gclose};
      h5::write_attribute(group.id, "index", double(b));
    }
    const auto& ir = interactions_;
    const std::size_t n = ir.size();
    std::vector<std::int64_t> steps;
    for (const auto& r : ir) steps.push_back(r.step);
    std::vector<hsize_t> dims{hsize_t(n)};
    h5::write_dataset(file.id, tmp, "/interactions/step", dims, steps.data(), H5T_STD_I64LE,
                      H5T_NATIVE_INT64);
    auto scalar = [&](const char* name, auto get) {
      put(file.id, tmp, std::string("/interactions/") + name, n, 1,
          column(ir, 1, [&](const InteractionRow& r) { return std::array<double, 1>{get(r)}; }));
    };
    scalar("a", [](const InteractionRow& r) { return double(r.record.a); });
    scalar("b", [](const InteractionRow& r) { return double(r.record.b); });
    scalar("gap", [](const InteractionRow& r) { return r.record.gap; });
    scalar("touching", [](const InteractionRow& r) { return r.record.touching ? 1.0 : 0.0; });
    scalar("in_range", [](const InteractionRow& r) { return r.record.in_range ? 1.0 : 0.0; });
    auto vec = [&](const char* name, auto get) {
      put(file.id, tmp, std::string("/interactions/") + name, n, 3, column(ir, 3, get));
    };
    vec("normal", [](const InteractionRow& r) { return a3(r.record.normal); });
    vec("point", [](const InteractionRow& r) { return a3(r.record.point); });
    vec("lubrication", [](const InteractionRow& r) { return a3(r.record.lubrication); });
    vec("contact", [](const InteractionRow& r) { return a3(r.record.contact); });
    const auto& ep = episodes_;
    std::vector<std::int64_t> first, last;
    for (const auto& e : ep) first.push_back(e.first), last.push_back(e.last);
    const std::vector<hsize_t> edims{hsize_t(ep.size())};
    h5::write_dataset(file.id, tmp, "/episodes/first", edims, first.data(), H5T_STD_I64LE,
                      H5T_NATIVE_INT64);
    h5::write_dataset(file.id, tmp, "/episodes/last", edims, last.data(), H5T_STD_I64LE,
                      H5T_NATIVE_INT64);
    auto escalar = [&](const char* name, auto get) {
      put(file.id, tmp, std::string("/episodes/") + name, ep.size(), 1,
          column(ep, 1, [&](const ContactEpisode& e) { return std::array<double, 1>{get(e)}; }));
    };
    escalar("a", [](const ContactEpisode& e) { return double(e.a); });
    escalar("b", [](const ContactEpisode& e) { return double(e.b); });
    escalar("min_gap", [](const ContactEpisode& e) { return e.min_gap; });
    escalar("peak_force", [](const ContactEpisode& e) { return e.peak_force; });
    escalar("solid", [](const ContactEpisode& e) { return e.solid ? 1.0 : 0.0; });
    h5::check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), tmp, "flush");
  });
}

namespace {

// Body names are the members of /bodies, placed by their "index" attribute.
std::vector<std::string> body_names(hid_t file_id, const fs::path& path) {
  std::vector<std::string> names;
  h5::Handle group{H5Gopen2(file_id, "/bodies", H5P_DEFAULT), H5Gclose};
  if (group.id < 0) throw std::runtime_error(fmt::format("{}: no /bodies group", path.string()));
  H5G_info_t info;
  H5Gget_info(group.id, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(group.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string name(len > 0 ? std::size_t(len) : 0, '\0');
    if (len <= 0 || H5Lget_name_by_idx(group.id, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                                       std::size_t(len) + 1, H5P_DEFAULT) < 0)
      throw std::runtime_error(fmt::format("{}: unreadable body name", path.string()));
    h5::Handle member{H5Gopen2(group.id, name.c_str(), H5P_DEFAULT), H5Gclose};
    double index = -1;
    h5::Handle attr{H5Aopen(member.id, "index", H5P_DEFAULT), H5Aclose};
    if (attr.id < 0 || H5Aread(attr.id, H5T_NATIVE_DOUBLE, &index) < 0 || index < 0 ||
        index >= double(info.nlinks))
      throw std::runtime_error(
          fmt::format("{}: body '{}' has no valid index attribute", path.string(), name));
    if (names.size() < info.nlinks) names.resize(info.nlinks);
    names[std::size_t(index)] = name;
  }
  return names;
}

// The pair records of /interactions.
std::vector<InteractionRow> read_interactions(hid_t file_id, const fs::path& path) {
  std::vector<InteractionRow> out;
  auto get = [&](const char* n) {
    return h5::read_doubles(file_id, path, std::string("/interactions/") + n);
  };
  const auto step = get("step"), a = get("a"), b = get("b"), gap = get("gap"),
             touching = get("touching"), normal = get("normal"), point = get("point"),
             lub = get("lubrication"), con = get("contact");
  // Files written before the paper's range was recorded apart: a force meant in range then.
  const bool has_range = H5Lexists(file_id, "/interactions/in_range", H5P_DEFAULT) > 0;
  const auto in_range = has_range ? get("in_range") : std::vector<double>{};
  for (std::size_t i = 0; i < step.size(); ++i) {
    InteractionRow r;
    r.step = std::int64_t(step[i]);
    r.record.a = int(a[i]);
    r.record.b = int(b[i]);
    r.record.gap = gap[i];
    r.record.touching = touching[i] != 0;
    r.record.normal = v3(normal, i);
    r.record.point = v3(point, i);
    r.record.lubrication = v3(lub, i);
    r.record.contact = v3(con, i);
    r.record.in_range =
        has_range ? in_range[i] != 0 : (r.record.lubrication + r.record.contact).norm() > 0;
    out.push_back(r);
  }
  return out;
}

}  // namespace

Trajectory Trajectory::read(const fs::path& path) {
  const h5::Quiet quiet;
  h5::Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0)
    throw std::runtime_error(fmt::format("HDF5: cannot open {} as a trajectory", path.string()));
  const std::vector<std::string> names = body_names(file.id, path);
  Trajectory t(names);
  for (std::size_t b = 0; b < names.size(); ++b) {
    const std::string g = "/bodies/" + names[b] + "/";
    auto get = [&](const char* n) { return h5::read_doubles(file.id, path, g + n); };
    const auto step = get("step"), time = get("time"), pos = get("position"), vel = get("velocity"),
               ang = get("angular_velocity"), q = get("orientation"), hf = get("hydro_force"),
               ht = get("hydro_torque"), lf = get("lubrication_force"),
               lt = get("lubrication_torque"), cf = get("contact_force"),
               ct = get("contact_torque");
    for (std::size_t i = 0; i < step.size(); ++i) {
      BodyRow r;
      r.step = std::int64_t(step[i]);
      r.time = time[i];
      r.pose.position = v3(pos, i);
      r.pose.velocity = v3(vel, i);
      r.pose.angular_velocity = v3(ang, i);
      r.pose.orientation = body::Quat(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
      r.hydro = {v3(hf, i), v3(ht, i)};
      r.lubrication = {v3(lf, i), v3(lt, i)};
      r.contact = {v3(cf, i), v3(ct, i)};
      t.rows_[b].push_back(r);
    }
  }
  t.interactions_ = read_interactions(file.id, path);
  t.episodes_logged_ = H5Lexists(file.id, "/episodes", H5P_DEFAULT) > 0;
  if (t.episodes_logged_) {
    auto eget = [&](const char* n) {
      return h5::read_doubles(file.id, path, std::string("/episodes/") + n);
    };
    const auto ea = eget("a"), eb = eget("b"), first = eget("first"), last = eget("last"),
               min_gap = eget("min_gap"), peak = eget("peak_force"), solid = eget("solid");
    for (std::size_t i = 0; i < ea.size(); ++i)
      t.episodes_.push_back({int(ea[i]), int(eb[i]), std::int64_t(first[i]), std::int64_t(last[i]),
                             min_gap[i], peak[i], solid[i] != 0});
  }
  return t;
}

}  // namespace settler::io
