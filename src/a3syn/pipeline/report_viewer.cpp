#include "a3syn/pipeline/report_viewer.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <system_error>

#include "a3syn/core/base64.h"
#include "a3syn/core/file_io.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

//! three.js files the page loads, relative to three_dir, and their names in viewer/.
struct ThreeFile {
  const char* from;
  const char* to;
};
constexpr ThreeFile kThreeFiles[] = {
    {"build/three.min.js", "three.min.js"},
    {"examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
    {"examples/js/controls/OrbitControls.js", "OrbitControls.js"},
    {"LICENSE", "three-LICENSE.txt"},
};

// The viewer itself: loads both embedded GLBs, orbits, toggles the pose. It marks itself
// ready (window.a3synViewer.ready) after the first frame with the models, so a test knows
// when to look; every failure goes to console.error and the status line.
constexpr const char* kViewerScript = R"js((function () {
  'use strict';
  const status = document.getElementById('a3syn-viewer-status');
  const say = (text) => { if (status) status.textContent = text; };
  const fail = (what, e) => { say(what + ': ' + e); console.error('a3syn viewer: ' + what, e); };
  const cfg = window.A3SYN_VIEWER;
  if (!cfg || !window.THREE || !THREE.GLTFLoader || !THREE.OrbitControls) {
    fail('not loaded', 'viewer/ is incomplete');
    return;
  }
  const mask = window.location.hash === '#mask';
  const box = document.getElementById('a3syn-viewer');
  const renderer = new THREE.WebGLRenderer({antialias: !mask, preserveDrawingBuffer: true});
  renderer.setPixelRatio(1);
  renderer.setSize(cfg.width, cfg.height);
  renderer.outputEncoding = THREE.sRGBEncoding;
  box.appendChild(renderer.domElement);
  const world = new THREE.Scene();
  world.background = new THREE.Color(mask ? 0x000000 : 0xeeeeee);
  world.add(new THREE.HemisphereLight(0xffffff, 0x555555, 1.0));
  const sun = new THREE.DirectionalLight(0xffffff, 0.7);
  sun.position.set(1, 2, 1.5);
  world.add(sun);
  const c = cfg.camera;
  const camera = new THREE.PerspectiveCamera(c.fov_y_deg, cfg.width / cfg.height, c.near, c.far);
  camera.position.fromArray(c.eye);
  camera.up.fromArray(c.up);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.fromArray(c.target);
  controls.update();
  const draw = () => renderer.render(world, camera);
  controls.addEventListener('change', draw);

  const bytes = (b64) => {
    const s = atob(b64);
    const a = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) a[i] = s.charCodeAt(i);
    return a.buffer;
  };
  const loader = new THREE.GLTFLoader();
  const load = (b64) => new Promise((ok, no) => loader.parse(bytes(b64), '', ok, no));
  Promise.all([load(cfg.models.posed), load(cfg.models.initial)]).then(([posed, initial]) => {
    const sceneNode = posed.scene.children.find((o) => o.name === cfg.scene_node) || null;
    const solvedParts = posed.scene.children.filter((o) => o !== sceneNode);
    for (const root of [posed.scene, initial.scene]) {
      root.traverse((o) => {
        if (!o.isMesh) return;
        // Skinned meshes keep their rest bounds; a posed one must not be culled by them.
        o.frustumCulled = false;
        if (mask) o.material = new THREE.MeshBasicMaterial({color: 0xffffff});
      });
      world.add(root);
    }
    if (mask && sceneNode) sceneNode.visible = false;
    const show = (which) => {
      for (const o of solvedParts) o.visible = which === 'solved';
      initial.scene.visible = which === 'initial';
      draw();
      say(which === 'solved' ? 'solved pose' : 'initial pose (as dropped)');
    };
    for (const input of document.querySelectorAll('input[name="a3syn-pose"]'))
      input.addEventListener('change', () => show(input.value));
    show('solved');
    window.a3synViewer = {ready: true, show: show};
  }).catch((e) => fail('cannot load the models', e));
})();
)js";

void write_copy(const fs::path& from, const fs::path& to) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(from);
  write_file_atomic(to, bytes.data(), bytes.size());
}

std::string base64_file(const fs::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return encode_base64(bytes.data(), bytes.size());
}

}  // namespace

std::string write_report_viewer(const fs::path& dir, const fs::path& three_dir,
                                const ReportViewerFiles& files, const Camera& camera,
                                const Vec3& target) {
  if (three_dir.empty()) return "no three.js directory was given";
  for (const ThreeFile& f : kThreeFiles) {
    std::error_code ec;
    if (!fs::is_regular_file(three_dir / f.from, ec))
      return "three.js is not installed (" + (three_dir / f.from).string() +
             " is missing; scripts/setup.sh installs it)";
  }
  const fs::path out = dir / "viewer";
  for (const ThreeFile& f : kThreeFiles) write_copy(three_dir / f.from, out / f.to);
  write_file_atomic(out / "a3syn_viewer.js", std::string(kViewerScript));

  const Vec3 eye = camera.position();
  const Vec3 up = camera.R.row(1).transpose();
  const double distance = (target - eye).norm();
  const nlohmann::json config = {
      {"width", camera.width},
      {"height", camera.height},
      {"scene_node", files.scene_node},
      {"camera",
       {{"eye", {eye.x(), eye.y(), eye.z()}},
        {"up", {up.x(), up.y(), up.z()}},
        {"target", {target.x(), target.y(), target.z()}},
        {"fov_y_deg", 2 * std::atan(0.5 * camera.height / camera.fy) * 180 / std::numbers::pi},
        {"near", 0.01 * distance},
        {"far", 100 * distance}}}};
  // The GLBs go in as strings after the small config so the file stays readable at its top.
  std::string js = "window.A3SYN_VIEWER = " + config.dump() + ";\n";
  js += "window.A3SYN_VIEWER.models = {\n  posed: \"" + base64_file(files.posed_glb) +
        "\",\n  initial: \"" + base64_file(files.initial_glb) + "\"\n};\n";
  write_file_atomic(out / "models.js", js);
  return {};
}

std::string report_viewer_html(const std::string& unavailable) {
  if (!unavailable.empty()) return "<h2>3D view</h2>\n<p>no 3D viewer: " + unavailable + "</p>\n";
  return "<h2>3D view</h2>\n"
         "<div id=\"a3syn-viewer\"></div>\n"
         "<p><label><input type=\"radio\" name=\"a3syn-pose\" value=\"solved\" checked> solved "
         "pose</label> <label><input type=\"radio\" name=\"a3syn-pose\" value=\"initial\"> "
         "initial pose</label> &mdash; drag to orbit, wheel to zoom, right-drag to pan &mdash; "
         "<span id=\"a3syn-viewer-status\">loading&hellip;</span></p>\n"
         "<script src=\"viewer/three.min.js\"></script>\n"
         "<script src=\"viewer/GLTFLoader.js\"></script>\n"
         "<script src=\"viewer/OrbitControls.js\"></script>\n"
         "<script src=\"viewer/models.js\"></script>\n"
         "<script src=\"viewer/a3syn_viewer.js\"></script>\n";
}

}  // namespace a3syn
