// SPDX-License-Identifier: Apache-2.0
// The lookdev report's page (lookdev/report.h). Data arrive as scripts that call the functions
// of `creaseReport` (report/data.js, report/cells/I.js, report/luts/I.js; lookdev/report_data.h
// describes their packing), because a page opened from file:// may not fetch() files or read the
// pixels of images it loads. Every name from the data is set as textContent, never as markup.
'use strict';

const creaseReport = (() => {
  const state = {
    data: null,
    pixels: new Map(),   // cell index -> Float32Array, planar R, G, B
    luts: new Map(),     // view index -> its program's function, or a lattice's Float32Array
    waiting: new Map(),  // script file -> {resolve, reject}
    camera: 0,
    view: 0,
    exposure: 0,
    a: null,
    b: null,
    mode: 'wipe',
    wipe: 0.5,
    steps: new Map(),    // sweep name -> chosen step position
    sort: {key: null, up: true},
  };

  // binary16 bit pattern -> value.
  const HALF = new Float32Array(65536);
  for (let h = 0; h < 65536; ++h) {
    const sign = h & 0x8000 ? -1 : 1, e = (h >> 10) & 0x1f, m = h & 0x3ff;
    HALF[h] = e === 0 ? sign * m * 2 ** -24
            : e === 31 ? (m ? NaN : sign * Infinity)
            : sign * (1 + m / 1024) * 2 ** (e - 15);
  }

  // pack_planes (lookdev/report_data.h): `width`-byte values, delta-coded per plane.
  async function unpack(text, planes, width) {
    const binary = atob(text);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    const raw = new Uint8Array(await new Response(stream).arrayBuffer());
    const total = raw.length / width, n = total / planes;
    const out = new Float32Array(total);
    const bits = width === 4 ? new Uint32Array(out.buffer) : null;
    for (let p = 0; p < planes; ++p) {
      let previous = 0;
      for (let i = 0, k = p * n; i < n; ++i, ++k) {
        if (bits) {
          const delta = raw[k] | (raw[total + k] << 8) | (raw[2 * total + k] << 16) |
                        (raw[3 * total + k] << 24);
          previous = (previous + delta) >>> 0;
          bits[k] = previous;
        } else {
          previous = (previous + (raw[k] | (raw[total + k] << 8))) & 0xffff;
          out[k] = HALF[previous];
        }
      }
    }
    return out;
  }

  function load(file) {
    return new Promise((resolve, reject) => {
      state.waiting.set(file, {resolve, reject});
      const script = document.createElement('script');
      script.src = file;
      script.onerror = () => reject(new Error('cannot load ' + file));
      document.body.appendChild(script);
    });
  }

  function arrived(file, promise) {
    const w = state.waiting.get(file);
    if (!w) return;
    state.waiting.delete(file);
    promise.then(w.resolve, w.reject);
  }

  const cellPromises = new Map(), lutPromises = new Map();
  function cellPixels(i) {
    const cell = state.data.cells[i];
    if (!cell.pixels) return Promise.resolve(null);
    if (!cellPromises.has(i)) cellPromises.set(i, load(cell.pixels).then((px) => {
      state.pixels.set(i, px);
      return px;
    }));
    return cellPromises.get(i);
  }
  function viewLut(v) {
    const view = state.data.views[v];
    if (view.kind === 'identity') return Promise.resolve(null);
    if (!lutPromises.has(v)) lutPromises.set(v, load(view.file).then((lut) => {
      state.luts.set(v, lut);
      return lut;
    }));
    return lutPromises.get(v);
  }

  // --- a view's steps (io/colour_program.h), applied in double precision as OCIO applies them ---
  const FLT_MIN = 1.1754943508222875e-38;
  // out = f(x) for a monitor curve's toe and power, per channel: e_b = o/(γ − 1) is the break in
  // the encoded domain, l_b = ((e_b + o)/(1 + o))^γ its linear value, and the toe is the line
  // through 0 meeting the power law there with the same slope.
  function monCurve(gamma, offset, negative, toLinear) {
    return [0, 1, 2].map((c) => {
      const g = gamma[c], o = offset[c];
      const eb = o / (g - 1), lb = ((eb + o) / (1 + o)) ** g;
      // With no offset there is no toe: the power law down to 0.
      const slope = o > 0 ? lb / eb : 0;
      const f = toLinear ? (e) => (e >= eb ? ((e + o) / (1 + o)) ** g : e * slope)
                         : (l) => (l >= lb ? (1 + o) * l ** (1 / g) - o : o > 0 ? l / slope : 0);
      return negative === 'mirror' ? (x) => (x < 0 ? -f(-x) : f(x)) : f;
    });
  }
  // The ACES 1.0 saturation measure, with the noise floor of the RRT's modules.
  function acesSaturation(r, g, b) {
    const lo = Math.min(r, g, b), hi = Math.max(r, g, b);
    return (Math.max(1e-10, hi) - Math.max(1e-10, lo)) / Math.max(1e-2, hi);
  }
  // Each function changes v, a Float64Array(3) of R, G, B, in place.
  function compileStep(s) {
    switch (s.op) {
      case 'matrix': {
        const m = s.m;
        return (v) => {
          const r = v[0], g = v[1], b = v[2];
          v[0] = m[0] * r + m[1] * g + m[2] * b + m[3];
          v[1] = m[4] * r + m[5] * g + m[6] * b + m[7];
          v[2] = m[8] * r + m[9] * g + m[10] * b + m[11];
        };
      }
      case 'clamp': {
        const k = s.scale, o = s.offset;
        const lo = s.lo === null ? -Infinity : s.lo, hi = s.hi === null ? Infinity : s.hi;
        return (v) => {
          for (let c = 0; c < 3; ++c) v[c] = Math.min(Math.max(v[c] * k + o, lo), hi);
        };
      }
      case 'log': {
        const d = Math.log(s.base);
        return (v) => { for (let c = 0; c < 3; ++c) v[c] = Math.log(Math.max(v[c], FLT_MIN)) / d; };
      }
      case 'exp': {
        const b = s.base;
        return (v) => { for (let c = 0; c < 3; ++c) v[c] = b ** v[c]; };
      }
      case 'power': {
        const g = s.gamma, negative = s.negative;
        return (v) => {
          for (let c = 0; c < 3; ++c) {
            const x = v[c];
            v[c] = x >= 0 ? x ** g[c]
                 : negative === 'clamp' ? 0 : negative === 'mirror' ? -((-x) ** g[c]) : x;
          }
        };
      }
      case 'mon_curve_to_linear':
      case 'mon_curve_to_encoded': {
        const f = monCurve(s.gamma, s.offset, s.negative, s.op === 'mon_curve_to_linear');
        return (v) => { for (let c = 0; c < 3; ++c) v[c] = f[c](v[c]); };
      }
      case 'aces_glow_10':
        // ACES 1.0 RRT glow (rrt.ctl): gain 0.05 at YC ≤ 2/3 · 0.08, fading to 0 at 2 · 0.08,
        // weighted by a sigmoid of the saturation.
        return (v) => {
          const r = v[0], g = v[1], b = v[2];
          const yc = (r + g + b + 1.75 * Math.sqrt(Math.max(0, b * (b - g) + g * (g - r) +
                                                             r * (r - b)))) / 3;
          const x = (acesSaturation(r, g, b) - 0.4) * 5, sign = x < 0 ? -1 : 1;
          const t = Math.max(0, 1 - 0.5 * sign * x);
          const gain = 0.05 * (1 + sign * (1 - t * t)) * 0.5, mid = 0.08;
          const glow = yc >= 2 * mid ? 0 : yc <= 2 * mid / 3 ? gain : gain * (mid / yc - 0.5);
          for (let c = 0; c < 3; ++c) v[c] *= 1 + glow;
        };
      case 'aces_red_mod_10': {
        // ACES 1.0 RRT red modifier: red pulled towards 0.03 by 0.18 of the way, weighted by a
        // quadratic B-spline of hue 135° wide centred on red and by the saturation.
        const basis = [[0.25, 0, 0, 0], [-0.75, 0.75, 0.75, 0.25], [0.75, -1.5, 0, 1],
                       [-0.25, 0.75, -0.75, 0.25]];
        const invWidth = 4 / (135 * Math.PI / 180);
        return (v) => {
          const r = v[0], g = v[1], b = v[2];
          const hue = Math.atan2(Math.sqrt(3) * (g - b), 2 * r - (g + b));
          const knot = hue * invWidth + 2, j = Math.trunc(knot);
          if (j < 0 || j >= 4) return;
          const t = knot - j, k = basis[j];
          const weight = k[3] + t * (k[2] + t * (k[1] + t * k[0]));
          if (weight > 0) v[0] = r + weight * acesSaturation(r, g, b) * (0.03 - r) * 0.18;
        };
      }
      case 'aces_dark_to_dim_10':
        // ACES 1.0 ODT dim surround: RGB scaled by Y^(0.9811 − 1), Y the AP1 luminance.
        return (v) => {
          const y = Math.max(1e-10, 0.27222871678091454 * v[0] + 0.67408176581114831 * v[1] +
                                        0.053689517407937051 * v[2]);
          const k = y ** (0.9811 - 1);
          for (let c = 0; c < 3; ++c) v[c] *= k;
        };
      case 'table': {
        const {x0, x1, values} = s, n = values.length / 3, scale = (n - 1) / (x1 - x0);
        return (v) => {
          for (let c = 0; c < 3; ++c) {
            const t = (v[c] - x0) * scale, i = Math.min(Math.max(Math.floor(t), 0), n - 2);
            const a = values[c * n + i];
            v[c] = a + (t - i) * (values[c * n + i + 1] - a);
          }
        };
      }
      default:
        throw new Error('unknown colour step ' + s.op);
    }
  }
  function compileProgram(steps) {
    const fns = steps.map(compileStep);
    return (v) => { for (const f of fns) f(v); };
  }

  // --- the display transform: exposure, then the view's program, copy or lattice ---
  const v64 = new Float64Array(3);
  function shade(rgb, out) {
    // rgb: linear working-space values already scaled by the exposure; out: 8-bit codes.
    const view = state.data.views[state.view];
    if (view.kind === 'identity') {
      for (let c = 0; c < 3; ++c) out[c] = Math.round(Math.min(Math.max(rgb[c], 0), 1) * 255);
      return;
    }
    if (view.kind === 'program') {
      for (let c = 0; c < 3; ++c) v64[c] = rgb[c];
      state.luts.get(state.view)(v64);
      for (let c = 0; c < 3; ++c) out[c] = Math.round(Math.min(Math.max(v64[c], 0), 1) * 255);
      return;
    }
    // A lattice (lookdev/display_lut.h).
    const lut = state.luts.get(state.view);
    const n = view.size, plane = n * n * n;
    // y = axes · rgb, then each y_c to its lattice coordinate through the signed log2 shaper.
    const {offset, top, bottom} = state.data.shaper;
    const g = (y) => Math.sign(y) * Math.log2(1 + Math.abs(y) / offset);
    const lo = g(-bottom), range = g(top) - lo, axes = view.axes;
    const idx = [0, 0, 0], f = [0, 0, 0];
    for (let c = 0; c < 3; ++c) {
      const y = axes[3 * c] * rgb[0] + axes[3 * c + 1] * rgb[1] + axes[3 * c + 2] * rgb[2];
      let s = (g(Math.min(Math.max(y, -bottom), top)) - lo) / range;
      s = Math.min(Math.max(s, 0), 1) * (n - 1);
      idx[c] = Math.min(Math.floor(s), n - 2);
      f[c] = s - idx[c];
    }
    // The tetrahedron holding the point: walk from the cell's (0,0,0) corner to (1,1,1) one axis
    // at a time, the axes in decreasing order of their fraction.
    const order = [0, 1, 2].sort((p, q) => f[q] - f[p]);
    const step = [0, 0, 0];
    let last = (idx[0] * n + idx[1]) * n + idx[2];
    const acc = [lut[last], lut[plane + last], lut[2 * plane + last]];
    for (let k = 0; k < 3; ++k) {
      step[order[k]] = 1;
      const next = ((idx[0] + step[0]) * n + idx[1] + step[1]) * n + idx[2] + step[2];
      const w = f[order[k]];
      for (let c = 0; c < 3; ++c) acc[c] += w * (lut[c * plane + next] - lut[c * plane + last]);
      last = next;
    }
    for (let c = 0; c < 3; ++c) out[c] = Math.round(Math.min(Math.max(acc[c], 0), 1) * 255);
  }

  // Draws `source(x, y, rgb)` (linear RGB, false where there is nothing) into `canvas`.
  function paint(canvas, width, height, source) {
    canvas.width = width;
    canvas.height = height;
    const context = canvas.getContext('2d');
    const image = context.createImageData(width, height);
    const gain = 2 ** state.exposure, rgb = [0, 0, 0], code = [0, 0, 0];
    for (let y = 0, o = 0; y < height; ++y) {
      for (let x = 0; x < width; ++x, o += 4) {
        if (source(x, y, rgb)) {
          for (let c = 0; c < 3; ++c) rgb[c] *= gain;
          shade(rgb, code);
          image.data[o] = code[0];
          image.data[o + 1] = code[1];
          image.data[o + 2] = code[2];
        }
        image.data[o + 3] = 255;
      }
    }
    context.putImageData(image, 0, 0);
  }

  function sampler(i, step) {
    const cell = state.data.cells[i], px = state.pixels.get(i);
    const w = cell.width, h = cell.height, n = w * h;
    return (x, y, rgb) => {
      const sx = x * step, sy = y * step;
      if (!px || sx >= w || sy >= h) return false;
      const k = sy * w + sx;
      rgb[0] = px[k];
      rgb[1] = px[n + k];
      rgb[2] = px[2 * n + k];
      return true;
    };
  }

  // --- names ---
  function cellName(i) {
    const d = state.data, c = d.cells[i];
    const parts = [d.lightings[c.lighting].name, d.variants[c.variant]];
    if (d.cameras.length > 1) parts.unshift(d.cameras[c.camera]);
    return parts.join(' / ');
  }
  function cellIndex(camera, lighting, variant) {
    return state.data.cells.findIndex(
        (c) => c.camera === camera && c.lighting === lighting && c.variant === variant);
  }
  function element(tag, text, className) {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    if (className) e.className = className;
    return e;
  }

  // Rows of the grid: a plain lighting, or a sweep's steps in order.
  function gridRows() {
    const rows = [], sweeps = new Map();
    state.data.lightings.forEach((l, i) => {
      if (!l.sweep) {
        rows.push({name: l.name, lightings: [i], sweep: null});
        return;
      }
      if (!sweeps.has(l.sweep)) {
        const row = {name: l.sweep, lightings: [], sweep: l.sweep};
        sweeps.set(l.sweep, row);
        rows.push(row);
      }
      sweeps.get(l.sweep).lightings.push(i);
    });
    for (const row of sweeps.values())
      row.lightings.sort((p, q) => state.data.lightings[p].step - state.data.lightings[q].step);
    return rows;
  }

  // --- the grid ---
  function drawThumbnail(canvas, i) {
    const cell = state.data.cells[i];
    const step = Math.max(1, Math.ceil(cell.width / 192));
    paint(canvas, Math.ceil(cell.width / step), Math.ceil(cell.height / step), sampler(i, step));
    canvas.style.width = Math.max(Math.ceil(cell.width / step), 96) + 'px';
  }

  function cellBox(i) {
    const cell = state.data.cells[i];
    const box = element('div', undefined, 'cell');
    if (cell.error || !cell.pixels) {
      box.appendChild(element('div', 'failed\n' + (cell.error || 'no pixels'), 'failed'));
    } else {
      const canvas = element('canvas');
      canvas.dataset.cell = String(i);
      box.appendChild(canvas);
      cellPixels(i).then(() => drawThumbnail(canvas, i));
    }
    const buttons = element('div', undefined, 'buttons');
    for (const slot of ['a', 'b']) {
      const button = element('button', slot.toUpperCase());
      button.type = 'button';
      button.dataset.cell = String(i);
      button.dataset.slot = slot;
      button.disabled = !cell.pixels;
      if (state[slot] === i) button.classList.add('chosen');
      button.addEventListener('click', () => choose(slot, i));
      buttons.appendChild(button);
    }
    box.appendChild(buttons);
    return box;
  }

  function buildGrid() {
    const d = state.data, table = document.getElementById('grid');
    table.replaceChildren();
    const head = element('tr');
    head.appendChild(element('th', ''));
    for (const v of d.variants) head.appendChild(element('th', v));
    table.appendChild(head);
    for (const row of gridRows()) {
      const tr = element('tr');
      const th = element('th');
      th.appendChild(element('div', row.name));
      const cells = [];
      const fill = () => {
        const position = row.sweep ? (state.steps.get(row.sweep) || 0) : 0;
        const lighting = row.lightings[position];
        if (row.sweep) label.textContent = d.lightings[lighting].name;
        d.variants.forEach((_, v) => {
          cells[v].replaceChildren(cellBox(cellIndex(state.camera, lighting, v)));
        });
      };
      let label = null;
      if (row.sweep) {
        const scrub = element('input', undefined, 'sweep');
        scrub.type = 'range';
        scrub.min = '0';
        scrub.max = String(row.lightings.length - 1);
        scrub.step = '1';
        scrub.value = String(state.steps.get(row.sweep) || 0);
        scrub.dataset.sweep = row.sweep;
        scrub.addEventListener('input', () => {
          state.steps.set(row.sweep, Number(scrub.value));
          fill();
        });
        label = element('div', '', 'hint');
        th.appendChild(scrub);
        th.appendChild(label);
      }
      tr.appendChild(th);
      d.variants.forEach(() => {
        const td = element('td');
        cells.push(td);
        tr.appendChild(td);
      });
      table.appendChild(tr);
      fill();
    }
  }

  function redrawGrid() {
    for (const canvas of document.querySelectorAll('#grid canvas')) {
      const i = Number(canvas.dataset.cell);
      if (state.pixels.has(i)) drawThumbnail(canvas, i);
    }
  }

  // --- comparing A and B ---
  function choose(slot, i) {
    state[slot] = i;
    for (const b of document.querySelectorAll('#grid button'))
      b.classList.toggle('chosen', Number(b.dataset.cell) === state[b.dataset.slot]);
    Promise.all([state.a, state.b].filter((c) => c !== null).map(cellPixels)).then(drawCompare);
  }

  function flipImage() {
    const d = state.data;
    if (state.a === null || state.b === null || d.reference === null) return null;
    const a = d.cells[state.a], b = d.cells[state.b];
    if (a.camera !== b.camera || a.lighting !== b.lighting) return null;
    if (a.variant === d.reference) return b.differences.flip || null;
    if (b.variant === d.reference) return a.differences.flip || null;
    return null;
  }

  function drawCompare() {
    const d = state.data;
    document.getElementById('a-label').textContent = state.a === null ? 'none' : cellName(state.a);
    document.getElementById('b-label').textContent = state.b === null ? 'none' : cellName(state.b);
    const flip = flipImage();
    const flipInput = document.querySelector('input[name=mode][value=flip]');
    flipInput.disabled = !flip;
    if (!flip && state.mode === 'flip') {
      state.mode = 'wipe';
      document.querySelector('input[name=mode][value=wipe]').checked = true;
    }
    const canvasA = document.getElementById('compare-a');
    const canvasB = document.getElementById('compare-b');
    const img = document.getElementById('flip');
    canvasB.hidden = state.mode !== 'side';
    canvasA.hidden = state.mode === 'flip';
    img.hidden = state.mode !== 'flip';
    document.getElementById('wipe-label').hidden = state.mode !== 'wipe';
    const note = document.getElementById('compare-note');
    note.textContent = '';
    if (state.mode === 'flip') {
      img.src = flip;
      note.textContent = 'ꟻLIP of the render against the reference, its colour scale in the image';
      return;
    }
    const a = state.a === null ? null : d.cells[state.a];
    const b = state.b === null ? null : d.cells[state.b];
    if (!a && !b) return;
    const width = Math.max(a ? a.width : 0, b ? b.width : 0);
    const height = Math.max(a ? a.height : 0, b ? b.height : 0);
    const zoom = Math.max(1, Math.floor(512 / width));
    const sa = a ? sampler(state.a, 1) : () => false;
    const sb = b ? sampler(state.b, 1) : () => false;
    if (state.mode === 'side') {
      paint(canvasA, width, height, sa);
      paint(canvasB, width, height, sb);
    } else if (state.mode === 'difference') {
      const pa = [0, 0, 0], pb = [0, 0, 0];
      paint(canvasA, width, height, (x, y, rgb) => {
        if (!sa(x, y, pa) || !sb(x, y, pb)) return false;
        for (let c = 0; c < 3; ++c) rgb[c] = Math.abs(pa[c] - pb[c]);
        return true;
      });
      note.textContent = '|A − B| in linear ' + d.working_space +
                         ', through the same exposure and view';
    } else {
      const split = Math.round(state.wipe * width);
      paint(canvasA, width, height, (x, y, rgb) => (x < split ? sa(x, y, rgb) : sb(x, y, rgb)));
      note.textContent = 'left of the split A, right of it B';
    }
    for (const c of [canvasA, canvasB]) c.style.width = width * zoom + 'px';
  }

  function setWipe(fraction) {
    state.wipe = Math.min(Math.max(fraction, 0), 1);
    document.getElementById('wipe').value = String(Math.round(state.wipe * 1000));
    if (state.mode === 'wipe') drawCompare();
  }

  // --- the metrics table ---
  function number(v) {
    if (v === 'inf') return Infinity;
    if (v === '-inf') return -Infinity;
    return v === null ? NaN : v;
  }
  function formatted(v, digits) {
    const n = number(v);
    if (n === Infinity) return '∞';
    if (n === -Infinity) return '−∞';
    return Number.isNaN(n) ? '' : n.toFixed(digits);
  }
  function buildMetrics() {
    const d = state.data;
    const rows = [];
    d.cells.forEach((c) => {
      if (!c.metrics) return;
      rows.push({camera: d.cameras[c.camera], lighting: d.lightings[c.lighting].name,
                 variant: d.variants[c.variant], relative_rmse: number(c.metrics.relative_rmse),
                 psnr_db: number(c.metrics.psnr_db), flip_mean: number(c.metrics.flip_mean),
                 raw: c.metrics});
    });
    document.getElementById('metrics-section').hidden = rows.length === 0;
    const {key, up} = state.sort;
    if (key) {
      rows.sort((p, q) => {
        const x = p[key], y = q[key];
        const order = typeof x === 'number' ? (x < y ? -1 : x > y ? 1 : 0)
                                            : String(x).localeCompare(String(y));
        return up ? order : -order;
      });
    }
    const body = document.querySelector('#metrics tbody');
    body.replaceChildren();
    for (const r of rows) {
      const tr = element('tr');
      tr.appendChild(element('td', r.camera));
      tr.appendChild(element('td', r.lighting));
      tr.appendChild(element('td', r.variant));
      tr.appendChild(element('td', formatted(r.raw.relative_rmse, 5), 'number'));
      tr.appendChild(element('td', formatted(r.raw.psnr_db, 2), 'number'));
      tr.appendChild(element('td', formatted(r.raw.flip_mean, 5), 'number'));
      body.appendChild(tr);
    }
    for (const th of document.querySelectorAll('#metrics th')) {
      th.classList.toggle('sorted-up', th.dataset.key === key && up);
      th.classList.toggle('sorted-down', th.dataset.key === key && !up);
    }
  }

  // --- the controls ---
  function redrawAll() {
    redrawGrid();
    drawCompare();
  }
  function chooseView(v) {
    state.view = v;
    const view = state.data.views[v];
    document.getElementById('view-note').textContent =
        view.kind === 'program'
        ? `OCIO's ${view.steps} steps, applied as crease convert applies them`
        : view.kind === 'identity' ? 'a copy, clamped to [0, 1]'
        : `baked ${view.size}³ lattice; within ${view.error.toFixed(2)} code values of ` +
              'crease convert over these renders';
    return viewLut(v).then(redrawAll);
  }

  function setUp() {
    const d = state.data;
    document.title = d.title;
    document.getElementById('title').textContent = d.title;
    document.getElementById('reference').textContent =
        d.reference === null ? 'no reference' : 'reference: ' + d.reference_label;
    document.getElementById('command').textContent = d.command;

    const camera = document.getElementById('camera');
    d.cameras.forEach((name, i) => {
      const o = element('option', name);
      o.value = String(i);
      camera.appendChild(o);
    });
    document.getElementById('camera-label').hidden = d.cameras.length < 2;
    camera.addEventListener('change', () => {
      state.camera = Number(camera.value);
      buildGrid();
    });

    // A configuration without displays: values are shown clamped, as a copy would show them.
    if (d.views.length === 0)
      d.views.push({display: 'none', view: 'clamped', kind: 'identity', size: 0, error: 0});
    const view = document.getElementById('view');
    d.views.forEach((v, i) => {
      const o = element('option', v.display + ' / ' + v.view);
      o.value = String(i);
      view.appendChild(o);
    });
    view.addEventListener('change', () => chooseView(Number(view.value)));

    const exposure = document.getElementById('exposure');
    const setExposure = (stops) => {
      state.exposure = stops;
      exposure.value = String(stops);
      document.getElementById('exposure-value').textContent =
          (stops >= 0 ? '+' : '−') + Math.abs(stops).toFixed(1);
      redrawAll();
    };
    exposure.addEventListener('input', () => setExposure(Number(exposure.value)));
    document.getElementById('exposure-reset').addEventListener('click', () => setExposure(0));

    for (const radio of document.querySelectorAll('input[name=mode]')) {
      radio.addEventListener('change', () => {
        state.mode = radio.value;
        drawCompare();
      });
    }
    const wipe = document.getElementById('wipe');
    wipe.addEventListener('input', () => setWipe(Number(wipe.value) / 1000));
    const canvas = document.getElementById('compare-a');
    let dragging = false;
    const drag = (e) => {
      const box = canvas.getBoundingClientRect();
      setWipe((e.clientX - box.left) / box.width);
    };
    canvas.addEventListener('pointerdown', (e) => {
      if (state.mode !== 'wipe') return;
      dragging = true;
      drag(e);
    });
    window.addEventListener('pointermove', (e) => { if (dragging) drag(e); });
    window.addEventListener('pointerup', () => { dragging = false; });

    for (const th of document.querySelectorAll('#metrics th')) {
      th.addEventListener('click', () => {
        state.sort = {key: th.dataset.key, up: state.sort.key === th.dataset.key ? !state.sort.up
                                                                                  : true};
        buildMetrics();
      });
    }

    buildMetrics();
    // The first two renders that have pixels start as A and B.
    const usable = d.cells.map((c, i) => (c.pixels ? i : -1)).filter((i) => i >= 0);
    if (usable.length > 0) state.a = usable[0];
    if (usable.length > 1) state.b = usable[1];
    chooseView(0).then(() => {
      buildGrid();
      const chosen = [state.a, state.b].filter((c) => c !== null);
      return Promise.all(chosen.map(cellPixels));
    }).then(() => {
      drawCompare();
      document.body.dataset.ready = 'true';
    });
  }

  return {
    state,
    data(d) {
      state.data = d;
      if (document.readyState === 'loading')
        document.addEventListener('DOMContentLoaded', setUp);
      else
        setUp();
    },
    pixels(i, text) {
      const file = state.data.cells[i].pixels;
      arrived(file, unpack(text, 3, 4));
    },
    lut(v, text) {
      arrived(state.data.views[v].file, unpack(text, 3, 2));
    },
    program(v, steps) {
      arrived(state.data.views[v].file, Promise.resolve(compileProgram(steps)));
    },
    // For tests and scripting: resolves once every load the page started has been drawn.
    whenIdle() {
      return Promise.all([...cellPromises.values(), ...lutPromises.values()])
          .then(() => new Promise((r) => requestAnimationFrame(() => r())));
    },
    setWipe,
    chooseView,
  };
})();
