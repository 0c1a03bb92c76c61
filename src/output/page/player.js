(function () {
  "use strict";
  var NS = "http://www.w3.org/2000/svg";
  function el(parent, tag, attrs) {
    var e = document.createElementNS(NS, tag);
    for (var k in attrs) { e.setAttribute(k, attrs[k]); }
    parent.appendChild(e);
    return e;
  }
  function pts(xs, ys, n) {
    var out = [];
    for (var i = 0; i < n; i++) { out.push(xs[i].toFixed(4) + "," + (-ys[i]).toFixed(4)); }
    return out.join(" ");
  }
  function setup(fig) {
    var drives = JSON.parse(fig.querySelector("script").textContent);
    var svg = fig.querySelector("svg.stage");
    var choice = fig.querySelector("select");
    var play = fig.querySelector("button.play");
    var scrub = fig.querySelector("input.scrub");
    var speed = fig.querySelector("select.speed");
    var clock = fig.querySelector("span.clock");
    var d, parts, timer = null, last = 0, t = 0;
    function draw() {
      while (svg.firstChild) { svg.removeChild(svg.firstChild); }
      var m = d.map, x0 = m[0], y0 = m[1], res = m[2], n = d.t.length;
      var xs = d.x.concat(d.rx), ys = d.y.concat(d.ry);
      for (var i = 0; i < d.wp.length; i += 2) { xs.push(d.wp[i]); ys.push(d.wp[i + 1]); }
      var lo = [Math.min.apply(null, xs), Math.min.apply(null, ys)];
      var hi = [Math.max.apply(null, xs), Math.max.apply(null, ys)];
      var pad = Math.max(3 * res, 0.15 * Math.max(hi[0] - lo[0], hi[1] - lo[1]), 4 * d.radius);
      lo = [Math.max(x0, lo[0] - pad), Math.max(y0, lo[1] - pad)];
      hi = [Math.min(x0 + m[3] * res, hi[0] + pad), Math.min(y0 + m[4] * res, hi[1] + pad)];
      var w = hi[0] - lo[0], h = hi[1] - lo[1];
      svg.setAttribute("viewBox", lo[0] + " " + (-hi[1]) + " " + w + " " + h);
      svg.setAttribute("height", Math.round(640 * Math.min(1.5, Math.max(0.4, h / w))));
      el(svg, "rect", {x: lo[0], y: -hi[1], width: w, height: h, fill: "#fff"});
      var stroke = w / 400;
      function cells(list, fill) {
        for (var i = 0; i < list.length; i += 2) {
          var cx = x0 + list[i] * res, cy = y0 + list[i + 1] * res;
          if (cx + res < lo[0] || cx > hi[0] || cy + res < lo[1] || cy > hi[1]) { continue; }
          el(svg, "rect", {x: cx, y: -(cy + res), width: res, height: res, fill: fill});
        }
      }
      cells(d.inf, "#c6d3ea");
      cells(d.occ, "#47566e");
      // The physical world's fixed obstacles over the planning cells:
      // [shape (0 cells or rect, 1 circle), x0, y0, x1, y1] each.
      var phys = el(svg, "g", {fill: "#e6781e", "fill-opacity": 0.85, stroke: "#555", "stroke-width": stroke / 2});
      for (var p = 0; p < d.phys.length; p += 5) {
        var px0 = d.phys[p + 1], py0 = d.phys[p + 2], px1 = d.phys[p + 3], py1 = d.phys[p + 4];
        if (px1 < lo[0] || px0 > hi[0] || py1 < lo[1] || py0 > hi[1]) { continue; }
        if (d.phys[p] === 1) {
          el(phys, "ellipse", {cx: (px0 + px1) / 2, cy: -(py0 + py1) / 2, rx: (px1 - px0) / 2, ry: (py1 - py0) / 2});
        } else {
          el(phys, "rect", {x: px0, y: -py1, width: px1 - px0, height: py1 - py0});
        }
      }
      if (640 * res / w >= 6) {
        var g = el(svg, "g", {stroke: "#e4e4e4", "stroke-width": stroke / 2});
        // Whole cells counted, not a sum of steps that drifts short.
        for (var cx = Math.floor((lo[0] - x0) / res); x0 + cx * res <= hi[0] + res / 2; cx++) {
          var gx = x0 + cx * res;
          el(g, "line", {x1: gx, x2: gx, y1: -lo[1], y2: -hi[1]});
        }
        for (var cy = Math.floor((lo[1] - y0) / res); y0 + cy * res <= hi[1] + res / 2; cy++) {
          var gy = y0 + cy * res;
          el(g, "line", {x1: lo[0], x2: hi[0], y1: -gy, y2: -gy});
        }
      }
      parts = {};
      parts.obs = el(svg, "g", {fill: "#b5651d", "fill-opacity": 0.7});
      parts.sensed = el(svg, "rect", {fill: "#ffd54f", "fill-opacity": 0.45, stroke: "#c79a00", "stroke-width": stroke, visibility: "hidden"});
      parts.path = el(svg, "polyline", {fill: "none", stroke: "#1f77b4", "stroke-width": 2 * stroke, "stroke-dasharray": (4 * stroke) + "," + (2 * stroke)});
      parts.target = el(svg, "circle", {r: Math.max(res / 4, 3 * stroke), fill: "none", stroke: "#1f77b4", "stroke-width": 1.5 * stroke});
      parts.off = el(svg, "g", {fill: "none", stroke: "#d62728", "stroke-width": 1.5 * stroke});
      parts.ghostTrail = el(svg, "polyline", {fill: "none", stroke: "#2ca02c", "stroke-width": stroke, "stroke-opacity": 0.7});
      parts.trail = el(svg, "polyline", {fill: "none", stroke: "#222", "stroke-width": 1.5 * stroke});
      parts.cols = el(svg, "g", {fill: "#d62728"});
      var r = Math.max(d.radius, 5 * stroke);
      parts.ghost = el(svg, "circle", {r: r, fill: "#2ca02c", "fill-opacity": 0.35, stroke: "#2ca02c", "stroke-width": stroke});
      parts.ghostHeading = el(svg, "line", {stroke: "#2ca02c", "stroke-width": 1.5 * stroke});
      parts.body = el(svg, "circle", {r: r, fill: "#ff7f0e", stroke: "#222", "stroke-width": stroke});
      parts.heading = el(svg, "line", {stroke: "#222", "stroke-width": 1.5 * stroke});
      parts.r = r;
      parts.res = res;
      el(svg, "circle", {cx: d.wp[0], cy: -d.wp[1], r: 2.5 * stroke, fill: "#222"});
      var gl = d.wp.length;
      var gx0 = d.wp[gl - 2], gy0 = -d.wp[gl - 1], arm = 4 * stroke;
      var goal = el(svg, "g", {stroke: "#d62728", "stroke-width": 2 * stroke});
      el(goal, "line", {x1: gx0 - arm, y1: gy0 - arm, x2: gx0 + arm, y2: gy0 + arm});
      el(goal, "line", {x1: gx0 - arm, y1: gy0 + arm, x2: gx0 + arm, y2: gy0 - arm});
      scrub.max = Math.max(0, n - 1);
      show(0);
    }
    function show(i) {
      var n = d.t.length;
      if (n === 0) { return; }
      i = Math.max(0, Math.min(n - 1, i));
      fig.setAttribute("data-frame", i);
      scrub.value = i;
      t = d.t[i];
      clock.textContent = "t = " + t.toFixed(1) + " s" + (i + 1 === n ? ", " + d.outcome : "");
      var x = d.x[i], y = d.y[i], th = d.th[i], r = parts.r, res = parts.res;
      parts.body.setAttribute("cx", x);
      parts.body.setAttribute("cy", -y);
      parts.body.setAttribute("fill", d.c[i] ? "#d62728" : "#ff7f0e");
      parts.heading.setAttribute("x1", x);
      parts.heading.setAttribute("y1", -y);
      parts.heading.setAttribute("x2", x + 2.5 * r * Math.cos(th));
      parts.heading.setAttribute("y2", -(y + 2.5 * r * Math.sin(th)));
      parts.trail.setAttribute("points", pts(d.x, d.y, i + 1));
      var k = Math.min(i, d.rx.length - 1);
      if (k >= 0) {
        parts.ghost.setAttribute("cx", d.rx[k]);
        parts.ghost.setAttribute("cy", -d.ry[k]);
        parts.ghostHeading.setAttribute("x1", d.rx[k]);
        parts.ghostHeading.setAttribute("y1", -d.ry[k]);
        parts.ghostHeading.setAttribute("x2", d.rx[k] + 2.5 * r * Math.cos(d.rth[k]));
        parts.ghostHeading.setAttribute("y2", -(d.ry[k] + 2.5 * r * Math.sin(d.rth[k])));
        parts.ghostTrail.setAttribute("points", pts(d.rx, d.ry, k + 1));
      } else {
        parts.ghost.setAttribute("visibility", "hidden");
      }
      var w = d.w[i], shown = d.mode === "plan-while-drive" ? Math.min(w + 1, d.wp.length / 2) : d.wp.length / 2;
      parts.path.setAttribute("points", pts(d.wp.filter(function (v, j) { return j % 2 === 0; }), d.wp.filter(function (v, j) { return j % 2 === 1; }), shown));
      parts.target.setAttribute("cx", d.wp[2 * Math.min(w, d.wp.length / 2 - 1)]);
      parts.target.setAttribute("cy", -d.wp[2 * Math.min(w, d.wp.length / 2 - 1) + 1]);
      while (parts.off.firstChild) { parts.off.removeChild(parts.off.firstChild); }
      var m = d.map, cur = -1;
      for (var j = 0; j < d.dec.length; j += 5) {
        if (d.dec[j] > i) { break; }
        cur = j;
        if (d.dec[j + 1] !== d.dec[j + 3] || d.dec[j + 2] !== d.dec[j + 4]) {
          el(parts.off, "rect", {x: m[0] + d.dec[j + 3] * res, y: -(m[1] + (d.dec[j + 4] + 1) * res), width: res, height: res});
          el(parts.off, "rect", {x: m[0] + d.dec[j + 1] * res, y: -(m[1] + (d.dec[j + 2] + 1) * res), width: res, height: res, "stroke-dasharray": (res / 8) + "," + (res / 8)});
        }
      }
      if (cur >= 0 && d.sensed > 0) {
        var s = d.sensed;
        parts.sensed.setAttribute("x", m[0] + (d.dec[cur + 1] - s) * res);
        parts.sensed.setAttribute("y", -(m[1] + (d.dec[cur + 2] + s + 1) * res));
        parts.sensed.setAttribute("width", (2 * s + 1) * res);
        parts.sensed.setAttribute("height", (2 * s + 1) * res);
        parts.sensed.setAttribute("visibility", "visible");
      } else {
        parts.sensed.setAttribute("visibility", "hidden");
      }
      while (parts.obs.firstChild) { parts.obs.removeChild(parts.obs.firstChild); }
      var at = -1;
      for (var o = 0; o < d.obs.length; o += 5) { if (d.obs[o] <= t + 1e-9) { at = d.obs[o]; } }
      for (o = 0; o < d.obs.length; o += 5) {
        if (d.obs[o] === at) {
          el(parts.obs, "rect", {x: d.obs[o + 1], y: -d.obs[o + 4], width: d.obs[o + 3] - d.obs[o + 1], height: d.obs[o + 4] - d.obs[o + 2]});
        }
      }
      while (parts.cols.firstChild) { parts.cols.removeChild(parts.cols.firstChild); }
      for (var c = 0; c < d.col.length; c += 3) {
        if (d.col[c] <= t + 1e-9) { el(parts.cols, "circle", {cx: d.col[c + 1], cy: -d.col[c + 2], r: 2 * r}); }
      }
    }
    function tick(now) {
      if (timer === null) { return; }
      var dt = (now - last) / 1000;
      last = now;
      var target = t + dt * Number(speed.value), i = Number(scrub.value);
      while (i + 1 < d.t.length && d.t[i + 1] <= target) { i++; }
      show(i);
      if (i + 1 >= d.t.length) { stop(); return; }
      t = target;
      timer = requestAnimationFrame(tick);
    }
    function stop() {
      if (timer !== null) { cancelAnimationFrame(timer); }
      timer = null;
      play.textContent = "play";
    }
    play.addEventListener("click", function () {
      if (timer !== null) { stop(); return; }
      if (Number(scrub.value) + 1 >= d.t.length) { show(0); }
      play.textContent = "pause";
      last = performance.now();
      timer = requestAnimationFrame(tick);
    });
    scrub.addEventListener("input", function () { stop(); show(Number(scrub.value)); });
    choice.addEventListener("change", function () { stop(); d = drives[Number(choice.value)]; draw(); });
    d = drives[0];
    draw();
  }
  var figs = document.querySelectorAll("figure.player");
  for (var i = 0; i < figs.length; i++) { setup(figs[i]); }
})();
