/* How a frame looks: the pitch, the players and the ball drawn on a canvas, in field metres
 * (x to the right goal, y downwards, angles in degrees clockwise, as in the log).
 *
 *   const pitch = Pitch.createPitch(canvas);
 *   pitch.render(game, frame, players, { selected, cones, trail });
 */
(function (global) {
  "use strict";

  const { STATE } = global.RcgLog;

  const COLORS = {
    left: "#f7c948", leftGoalie: "#62d69b", right: "#e8505b", rightGoalie: "#a98bff",
    leftText: "#1b1b1b", rightText: "#ffffff",
    grassA: "#2f7a3a", grassB: "#2b7135", surround: "#245e2d", line: "rgba(255,255,255,0.88)",
    ball: "#ffffff", outline: "rgba(10,12,16,0.75)", selected: "#4fb3ff",
    kick: "#ffffff", tackle: "#ff9f43", catch: "#7fd6ff", collide: "#ff5f5f",
  };
  /* FIFA pitch (rcssserver's PITCH_* constants); the goal width comes from server_param. */
  const PITCH = { length: 105, width: 68, penaltyLength: 16.5, penaltyWidth: 40.32, goalAreaLength: 5.5,
    goalAreaWidth: 18.32, circle: 9.15, spot: 11, corner: 1, goalDepth: 2.44 };
  const MARGIN = 4.5;       // metres of surround drawn around the pitch
  const PLAYER_R = 1.25;    // drawn radius in metres (a player is 0.3 m; drawn larger, as monitors do)
  const BALL_R = 0.55;
  const TRAIL = 12;         // frames of ball trail

  function createPitch(canvas) {
    const ctx = canvas.getContext("2d");
    let view = { scale: 1, cx: 0, cy: 0, dpr: 1, w: 0, h: 0 };
    let layer = null;  // the pitch, drawn once per size
    let goalWidth = 14.02;

    // --- geometry ------------------------------------------------------------------------------

    function layout() {
      const dpr = window.devicePixelRatio || 1;
      const w = canvas.clientWidth, h = canvas.clientHeight;
      if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
        canvas.width = Math.round(w * dpr);
        canvas.height = Math.round(h * dpr);
        layer = null;
      }
      const scale = Math.min(w / (PITCH.length + 2 * MARGIN + 2 * PITCH.goalDepth), h / (PITCH.width + 2 * MARGIN));
      view = { scale, cx: w / 2, cy: h / 2, dpr, w, h };
    }

    /* Canvas CSS pixels of field point (x, y): the field's y grows downwards, as on screen. */
    function toScreen(x, y) { return [view.cx + x * view.scale, view.cy + y * view.scale]; }

    /* The field point at canvas CSS pixels (sx, sy). */
    function toField(sx, sy) { return [(sx - view.cx) / view.scale, (sy - view.cy) / view.scale]; }

    /* Device pixels of a field point in the canvas bitmap (for reading what was drawn). */
    function fieldToCanvas(x, y) {
      const [sx, sy] = toScreen(x, y);
      return { x: sx * view.dpr, y: sy * view.dpr, scale: view.scale * view.dpr };
    }

    // --- drawing -------------------------------------------------------------------------------

    function drawPitch() {
      const out = document.createElement("canvas");
      out.width = canvas.width;
      out.height = canvas.height;
      const c = out.getContext("2d");
      c.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
      c.fillStyle = COLORS.surround;
      c.fillRect(0, 0, view.w, view.h);
      const L = PITCH.length / 2, W = PITCH.width / 2, s = view.scale;
      const stripes = 18, edge = 1.5;  // mowing stripes over the pitch and a strip beyond its lines
      for (let k = 0; k < stripes; k++) {
        const [x0, y0] = toScreen(-L + (k * PITCH.length) / stripes, -W - edge);
        c.fillStyle = k % 2 ? COLORS.grassA : COLORS.grassB;
        c.fillRect(x0, y0, (PITCH.length / stripes) * s + 0.5, (PITCH.width + 2 * edge) * s);
      }
      c.strokeStyle = COLORS.line;
      c.lineWidth = Math.max(1.2, 0.12 * s);
      const rect = (x0, y0, x1, y1) => {
        const [a, b] = toScreen(x0, y0), [d, e] = toScreen(x1, y1);
        c.strokeRect(a, b, d - a, e - b);
      };
      const arc = (x, y, r, a0, a1) => {
        const [sx, sy] = toScreen(x, y);
        c.beginPath(); c.arc(sx, sy, r * s, a0, a1); c.stroke();
      };
      const dot = (x, y, r) => {
        const [sx, sy] = toScreen(x, y);
        c.beginPath(); c.arc(sx, sy, Math.max(1.5, r * s), 0, 2 * Math.PI); c.fillStyle = COLORS.line; c.fill();
      };
      rect(-L, -W, L, W);
      c.beginPath();
      c.moveTo(...toScreen(0, -W)); c.lineTo(...toScreen(0, W)); c.stroke();
      arc(0, 0, PITCH.circle, 0, 2 * Math.PI);
      dot(0, 0, 0.25);
      for (const side of [-1, 1]) {
        const gx = side * L;
        rect(Math.min(gx, gx - side * PITCH.penaltyLength), -PITCH.penaltyWidth / 2,
          Math.max(gx, gx - side * PITCH.penaltyLength), PITCH.penaltyWidth / 2);
        rect(Math.min(gx, gx - side * PITCH.goalAreaLength), -PITCH.goalAreaWidth / 2,
          Math.max(gx, gx - side * PITCH.goalAreaLength), PITCH.goalAreaWidth / 2);
        dot(gx - side * PITCH.spot, 0, 0.25);
        // the penalty arc: the part of the 9.15 m circle round the spot outside the area
        const a = Math.acos((PITCH.penaltyLength - PITCH.spot) / PITCH.circle);
        if (side < 0) arc(gx + PITCH.spot, 0, PITCH.circle, -a, a);
        else arc(gx - PITCH.spot, 0, PITCH.circle, Math.PI - a, Math.PI + a);
        for (const cy of [-1, 1]) {
          const a0 = side < 0 ? (cy < 0 ? 0 : -Math.PI / 2) : (cy < 0 ? Math.PI / 2 : Math.PI);
          arc(gx, cy * W, PITCH.corner, a0, a0 + Math.PI / 2);
        }
        // the goal: net behind the line, posts at its mouth
        const g = goalWidth / 2;
        const [nx0, ny0] = toScreen(side < 0 ? gx - PITCH.goalDepth : gx, -g);
        c.fillStyle = "rgba(235,240,245,0.28)";
        c.fillRect(nx0, ny0, PITCH.goalDepth * s, 2 * g * s);
        c.save();
        c.strokeStyle = "rgba(255,255,255,0.35)";
        c.lineWidth = 1;
        for (let k = 1; k < 10; k++) {
          const yy = -g + (2 * g * k) / 10;
          c.beginPath(); c.moveTo(...toScreen(gx, yy)); c.lineTo(...toScreen(gx - side * -PITCH.goalDepth, yy)); c.stroke();
        }
        c.restore();
        rect(Math.min(gx, gx + side * PITCH.goalDepth), -g, Math.max(gx, gx + side * PITCH.goalDepth), g);
        for (const py of [-g, g]) dot(gx, py, 0.3);
      }
      return out;
    }

    function playerRadius() { return Math.max(5, PLAYER_R * view.scale); }
    function ballRadius() { return Math.max(3.5, BALL_R * view.scale); }

    function fillCircle(x, y, r, fill, stroke, width) {
      const [sx, sy] = toScreen(x, y);
      ctx.beginPath();
      ctx.arc(sx, sy, r, 0, 2 * Math.PI);
      if (fill) { ctx.fillStyle = fill; ctx.fill(); }
      if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = width; ctx.stroke(); }
    }

    function colorOf(j, goalie) {
      const left = j < 11;
      if (goalie) return left ? COLORS.leftGoalie : COLORS.rightGoalie;
      return left ? COLORS.left : COLORS.right;
    }

    function drawPlayer(j, p, selected, cones) {
      const s = view.scale;
      const r = playerRadius();
      const [sx, sy] = toScreen(p.x, p.y);
      if (!p.enabled) {
        ctx.globalAlpha = 0.35;
        fillCircle(p.x, p.y, r, null, "#c8ced6", 1.5);
        ctx.globalAlpha = 1;
        return;
      }
      const bodyRad = (p.body * Math.PI) / 180;
      const faceRad = ((p.body + p.neck) * Math.PI) / 180;
      if (cones || j === selected) {
        const reach = Math.min(view.w, view.h) * 0.18;
        const half = ((p.viewWidth / 2) * Math.PI) / 180;
        ctx.beginPath();
        ctx.moveTo(sx, sy);
        ctx.arc(sx, sy, reach, faceRad - half, faceRad + half);
        ctx.closePath();
        ctx.fillStyle = j === selected ? "rgba(79,179,255,0.16)" : "rgba(255,255,255,0.07)";
        ctx.fill();
      }
      // what the player is doing this cycle
      const st = p.state;
      const ring = st & STATE.TACKLE ? COLORS.tackle : st & STATE.CATCH ? COLORS.catch
        : st & STATE.KICK ? COLORS.kick : st & (STATE.PLAYER_COLLIDE | STATE.BALL_COLLIDE | STATE.POST_COLLIDE) ? COLORS.collide : null;
      if (ring) fillCircle(p.x, p.y, r + Math.max(2, 0.3 * s), null, ring, Math.max(1.5, 0.16 * s));
      if (j === selected) fillCircle(p.x, p.y, r + Math.max(4, 0.6 * s), null, COLORS.selected, 2);
      // body: a nose on the rim; face (body + neck): a line out of the rim
      ctx.beginPath();
      ctx.moveTo(sx + Math.cos(bodyRad) * (r + Math.max(4, 0.55 * s)), sy + Math.sin(bodyRad) * (r + Math.max(4, 0.55 * s)));
      ctx.lineTo(sx + Math.cos(bodyRad + 0.5) * r * 0.92, sy + Math.sin(bodyRad + 0.5) * r * 0.92);
      ctx.lineTo(sx + Math.cos(bodyRad - 0.5) * r * 0.92, sy + Math.sin(bodyRad - 0.5) * r * 0.92);
      ctx.closePath();
      ctx.fillStyle = "rgba(15,18,22,0.85)";
      ctx.fill();
      ctx.beginPath();
      ctx.moveTo(sx + Math.cos(faceRad) * r, sy + Math.sin(faceRad) * r);
      ctx.lineTo(sx + Math.cos(faceRad) * (r + Math.max(7, 1.3 * s)), sy + Math.sin(faceRad) * (r + Math.max(7, 1.3 * s)));
      ctx.strokeStyle = "rgba(255,255,255,0.85)";
      ctx.lineWidth = Math.max(1, 0.09 * s);
      ctx.stroke();
      fillCircle(p.x, p.y, r, colorOf(j, p.goalie), COLORS.outline, Math.max(1, 0.1 * s));
      ctx.fillStyle = j < 11 ? COLORS.leftText : COLORS.rightText;
      ctx.font = `700 ${Math.round(r * 1.0)}px system-ui, "DejaVu Sans", sans-serif`;
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText(String(p.unum), sx, sy + r * 0.05);
      if (st & (STATE.YELLOW_CARD | STATE.RED_CARD)) {
        ctx.fillStyle = st & STATE.RED_CARD ? "#ff2d2d" : "#ffe14d";
        ctx.fillRect(sx + r * 0.6, sy - r * 1.35, r * 0.45, r * 0.62);
      }
      if (!Number.isNaN(p.pointX)) {
        const [px, py] = toScreen(p.pointX, p.pointY);
        ctx.save();
        ctx.setLineDash([4, 4]);
        ctx.strokeStyle = "rgba(255,255,255,0.6)";
        ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(sx, sy); ctx.lineTo(px, py); ctx.stroke();
        ctx.restore();
      }
    }

    /* Draw frame k of game with its players (as published); no game: the empty pitch. */
    function render(game, k, players, { selected = -1, cones = false, trail = true } = {}) {
      layout();
      if (!layer) layer = drawPitch();
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.drawImage(layer, 0, 0);
      if (!game) return;
      ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
      // disabled players first (they stand off the pitch), then the rest, the selected one last
      const order = [...players.keys()].sort((a, b) => (players[a].enabled - players[b].enabled) || ((a === selected) - (b === selected)));
      for (const j of order) drawPlayer(j, players[j], selected, cones);
      const ball = game.ball;
      if (trail) {
        ctx.lineCap = "round";
        for (let t = Math.max(1, k - TRAIL + 1); t <= k; t++) {
          const [x0, y0] = toScreen(ball[4 * (t - 1)], ball[4 * (t - 1) + 1]);
          const [x1, y1] = toScreen(ball[4 * t], ball[4 * t + 1]);
          ctx.strokeStyle = `rgba(255,255,255,${(0.5 * (t - (k - TRAIL))) / TRAIL})`;
          ctx.lineWidth = Math.max(1, 0.2 * view.scale);
          ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
        }
      }
      fillCircle(ball[4 * k], ball[4 * k + 1], ballRadius(), COLORS.ball, "rgba(0,0,0,0.8)", Math.max(1, 0.08 * view.scale));
    }

    function setGoalWidth(width) { goalWidth = width; layer = null; }

    return { render, setGoalWidth, fieldToCanvas, toField, playerRadius, ballRadius, get view() { return view; } };
  }

  global.Pitch = { createPitch, COLORS, PLAYER_R };
})(window);
