"use strict";
// The lesson's 3D scene: meshcat's viewer, the scene's drawing commands replayed
// with meshcat's own handler, the second arm's meshes copied from the first's,
// and the tracks (scene_tracks.py) that place every moving node at each instant
// of the page's clock through meshcat's own set_transform.
const SlipkitScene = (() => {
  const decode = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const split = (path) => path.split("/").filter((part) => part.length > 0);

  function create(pane, data) {
    const viewer = new MeshCat.Viewer(pane);
    // meshcat's own menu (Open Controls) is replaced by the page's sliders.
    if (viewer.gui) viewer.gui.domElement.style.display = "none";
    const resize = () => viewer.set_3d_pane_size(pane.clientWidth, pane.clientHeight);
    window.onresize = resize;
    resize();
    const clock = data.clock;
    let tracks = [];

    // The commands come deflated (scene_tracks.packed_commands): inflate, then replay
    // each in order, as meshcat's own static page does.
    async function load() {
      const inflated = new Blob([decode(data.commands)]).stream().pipeThrough(new DecompressionStream("deflate"));
      const bytes = new Uint8Array(await new Response(inflated).arrayBuffer());
      const view = new DataView(bytes.buffer);
      for (let at = 0; at < bytes.length;) {
        const length = view.getUint32(at, true);
        viewer.handle_command_bytearray(bytes.slice(at + 4, at + 4 + length));  // a copy: meshcat reads .buffer
        at += 4 + length;
      }
      // Each model's meshes are in the page once: the other arms get copies (shared geometry).
      for (const [source, target] of data.mesh_copies) {
        const original = viewer.scene_tree.find(split(source).concat(["<object>"])).object;
        viewer.set_object(split(target), original.clone());
      }
      tracks = data.tracks.map((track) => ({
        node: viewer.scene_tree.find(split(track.path)), kind: track.kind, width: track.width,
        values: new Float32Array(decode(track.values).buffer),
      }));
    }

    // Every moving node where it is at `time` (s, the recording's clock).
    function draw(time) {
      const k = Math.min(clock.count - 1, Math.max(0, Math.round((time - clock.start) * clock.fps)));
      for (const track of tracks) {
        const row = track.values.subarray(k * track.width, (k + 1) * track.width);
        if (track.kind === "scale") track.node.object.scale.set(row[0], row[1], row[2]);
        else track.node.set_transform(row);
      }
      viewer.set_dirty();
    }

    return { viewer, load, draw };
  }

  return { create };
})();
