// The survey's 3-D grasp viewer, no library: each <canvas class="viewer" data-src="...">
// fetches its scene {"parts": [{"rgb": [r, g, b], "v": [[x, y, z], ...], "f": [[i, j, k], ...]}]}
// (object frame, metres, z up) and draws it as flat-shaded triangles, far ones first
// (painter's algorithm). Dragging rotates the view (yaw about z, pitch about the screen x).
"use strict";

(function () {
  const LIGHT = unit([-0.35, -0.8, 0.5]); // in view coordinates: from the viewer, above left

  function unit(v) {
    const n = Math.hypot(v[0], v[1], v[2]) || 1;
    return [v[0] / n, v[1] / n, v[2] / n];
  }

  // The scene as one list of triangles [a, b, c, rgb 0-255], centred, with its radius.
  function prepare(scene) {
    const tris = [];
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (const part of scene.parts || []) {
      const rgb = part.rgb || [0.7, 0.7, 0.7];
      const scale = Math.max(rgb[0], rgb[1], rgb[2]) > 1 ? 1 : 255; // 0-1 or 0-255
      const colour = rgb.map((c) => Math.round(c * scale));
      for (const p of part.v) {
        for (let i = 0; i < 3; i++) {
          lo[i] = Math.min(lo[i], p[i]);
          hi[i] = Math.max(hi[i], p[i]);
        }
      }
      for (const f of part.f) tris.push([part.v[f[0]], part.v[f[1]], part.v[f[2]], colour]);
    }
    const centre = [0, 1, 2].map((i) => (tris.length ? (lo[i] + hi[i]) / 2 : 0));
    let radius = 0;
    for (const t of tris) {
      for (let j = 0; j < 3; j++) {
        const p = t[j];
        radius = Math.max(radius, Math.hypot(p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]));
      }
    }
    return { tris, centre, radius: radius || 1 };
  }

  // Object point -> view coordinates [right, depth (away from the viewer), up].
  function toView(p, c, yaw, pitch) {
    const x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    const x1 = x * Math.cos(yaw) - y * Math.sin(yaw);
    const y1 = x * Math.sin(yaw) + y * Math.cos(yaw);
    return [x1, y1 * Math.cos(pitch) - z * Math.sin(pitch), y1 * Math.sin(pitch) + z * Math.cos(pitch)];
  }

  function draw(canvas, model, yaw, pitch) {
    const ctx = canvas.getContext("2d");
    const w = canvas.width, h = canvas.height;
    const s = (0.45 * Math.min(w, h)) / model.radius;
    ctx.fillStyle = "#f0f0f0";
    ctx.fillRect(0, 0, w, h);
    const faces = model.tris.map((t) => {
      const a = toView(t[0], model.centre, yaw, pitch);
      const b = toView(t[1], model.centre, yaw, pitch);
      const c = toView(t[2], model.centre, yaw, pitch);
      const u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
      const v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
      const n = unit([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]);
      const shade = 0.3 + 0.7 * Math.abs(n[0] * LIGHT[0] + n[1] * LIGHT[1] + n[2] * LIGHT[2]);
      return { pts: [a, b, c], depth: (a[1] + b[1] + c[1]) / 3, shade, rgb: t[3] };
    });
    faces.sort((f, g) => g.depth - f.depth); // farthest first
    for (const f of faces) {
      const col = `rgb(${f.rgb.map((c) => Math.round(c * f.shade)).join(",")})`;
      ctx.beginPath();
      f.pts.forEach((p, i) => {
        const x = w / 2 + s * p[0], y = h / 2 - s * p[2];
        if (i === 0) ctx.moveTo(x, y);
        else ctx.lineTo(x, y);
      });
      ctx.closePath();
      ctx.fillStyle = col;
      ctx.strokeStyle = col; // hides the hairline seams between neighbours
      ctx.lineWidth = 0.5;
      ctx.fill();
      ctx.stroke();
    }
  }

  function message(canvas, text) {
    const ctx = canvas.getContext("2d");
    ctx.fillStyle = "#555";
    ctx.font = "14px sans-serif";
    ctx.fillText(text, 10, 20);
  }

  function attach(canvas) {
    message(canvas, "Loading 3-D view...");
    fetch(canvas.dataset.src, { credentials: "same-origin" })
      .then((r) => (r.ok ? r.json() : Promise.reject(new Error(String(r.status)))))
      .then((scene) => {
        const model = prepare(scene);
        const view = { yaw: 0.6, pitch: 0.35, drag: null, queued: false };
        const redraw = () => {
          view.queued = false;
          draw(canvas, model, view.yaw, view.pitch);
        };
        canvas.addEventListener("pointerdown", (e) => {
          view.drag = [e.clientX, e.clientY];
          canvas.setPointerCapture(e.pointerId);
        });
        canvas.addEventListener("pointermove", (e) => {
          if (!view.drag) return;
          view.yaw += 0.01 * (e.clientX - view.drag[0]);
          view.pitch = Math.max(-1.5, Math.min(1.5, view.pitch + 0.01 * (e.clientY - view.drag[1])));
          view.drag = [e.clientX, e.clientY];
          if (!view.queued) {
            view.queued = true;
            requestAnimationFrame(redraw);
          }
        });
        const stop = () => { view.drag = null; };
        canvas.addEventListener("pointerup", stop);
        canvas.addEventListener("pointercancel", stop);
        redraw();
      })
      .catch(() => message(canvas, "3-D view unavailable"));
  }

  document.addEventListener("DOMContentLoaded", () => {
    document.querySelectorAll("canvas.viewer").forEach(attach);
  });
})();
