// sim2d3d report: filters, paging and cards for the episodes blob; sortable tables.
// State lives in the URL hash (#scene=a&failure=none&success=true&sweep.policy.noise_px=0.0&page=2&per=50),
// so a filtered view is a link. Episode text is untrusted: it is only ever set as textContent.
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("episodes").textContent);
  var eps = data.episodes;
  var filters = (data.runs.length > 1 ? ["run"] : []).concat(["scene", "failure", "success"],
    data.swept_keys.map(function (k) { return "sweep." + k; }));

  function value(ep, f) {
    if (f === "success") return ep.success ? "true" : "false";
    if (f.indexOf("sweep.") === 0) return ep.sweep[f.slice(6)];
    return String(ep[f]);
  }
  function params() { return new URLSearchParams(location.hash.replace(/^#/, "")); }
  function setParam(k, v) {
    var p = params();
    if (v === "" || v === null) p.delete(k); else p.set(k, v);
    if (k !== "page") p.delete("page");
    location.hash = p.toString();
  }
  function el(tag, cls, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined && text !== null) e.textContent = String(text);
    return e;
  }
  function numSort(a, b) {
    var x = Number(a), y = Number(b);
    if (a.trim() !== "" && b.trim() !== "" && !isNaN(x) && !isNaN(y)) return x - y;
    return a.localeCompare(b, undefined, {numeric: true});
  }

  function buildFilters() {
    var box = document.getElementById("filters");
    filters.forEach(function (f) {
      var seen = {};
      eps.forEach(function (ep) { seen[value(ep, f)] = (seen[value(ep, f)] || 0) + 1; });
      var label = el("label", "", f + " ");
      var sel = el("select");
      sel.dataset.filter = f;
      sel.appendChild(el("option", "", "all")).value = "";
      Object.keys(seen).sort(numSort).forEach(function (v) {
        var o = el("option", "", v + " (" + seen[v] + ")");
        o.value = v;
        sel.appendChild(o);
      });
      sel.addEventListener("change", function () { setParam(f, sel.value); });
      label.appendChild(sel);
      box.appendChild(label);
    });
  }

  function kv(parent, key, val) {
    if (val === undefined || val === null || val === "" || (Array.isArray(val) && !val.length)) return;
    var d = el("div", "kv");
    d.appendChild(el("b", "", key + ": "));
    d.appendChild(document.createTextNode(Array.isArray(val) ? val.join(", ") : String(val)));
    parent.appendChild(d);
  }
  function pics(card, ep) {
    var box = el("div", "pics");
    ["prompt", "overlay"].forEach(function (n) {
      var m = ep.media[n];
      if (!m) return;
      var a = el("a");
      a.href = m.full;
      var img = el("img");
      img.src = m.thumb; img.alt = n; img.loading = "lazy"; img.title = n;
      a.appendChild(img);
      box.appendChild(a);
    });
    if (box.childNodes.length) card.appendChild(box);
    if (ep.media.video) {
      var v = el("video");
      v.src = ep.media.video; v.controls = true; v.preload = "none";
      card.appendChild(v);
    }
  }
  function card(ep) {
    var c = el("div", "card" + (ep.success ? " ok" : ""));
    c.dataset.key = ep.key;
    c.appendChild(el("h4", "", (data.runs.length > 1 ? ep.run + ": " : "") + ep.key));
    c.appendChild(el("span", "badge" + (ep.success ? " ok" : ""),
      ep.success ? "success" : ep.failure === "none" ? "no success" : ep.failure));
    pics(c, ep);
    kv(c, "instruction", ep.instruction);
    kv(c, "failure", ep.failure + (ep.detail ? " (" + ep.detail + ")" : ""));
    kv(c, "progress", ep.progress);
    kv(c, "measure", ep.measure);
    kv(c, "parse", ep.parse + (ep.parse_problems.length ? " [" + ep.parse_problems.join(", ") + "]" : ""));
    kv(c, "lift flags", ep.lift);
    kv(c, "skill flags", ep.skill);
    kv(c, "flags", ep.flags);
    kv(c, "metrics", Object.keys(ep.metrics).map(function (k) {
      var v = ep.metrics[k];
      return k + " " + (typeof v === "number" ? +v.toFixed(3) : "n/a");
    }));
    Object.keys(ep.sweep).forEach(function (k) { kv(c, k, ep.sweep[k]); });
    ep.answers.forEach(function (a, i) {
      var d = el("details");
      d.appendChild(el("summary", "", "answer " + (i + 1)));
      d.appendChild(el("pre", "answer", a === null ? "(no answer)" : a));
      c.appendChild(d);
    });
    if (ep.subgoals) {
      var s = el("details");
      s.appendChild(el("summary", "", "subgoals"));
      s.appendChild(el("pre", "", JSON.stringify(ep.subgoals, null, 1)));
      c.appendChild(s);
    }
    return c;
  }

  function pager(page, pages) {
    var box = document.getElementById("pager");
    box.replaceChildren();
    [["« first", 1], ["‹ prev", page - 1], ["next ›", page + 1], ["last »", pages]].forEach(function (b) {
      var btn = el("button", "", b[0]);
      btn.disabled = b[1] < 1 || b[1] > pages || b[1] === page;
      btn.addEventListener("click", function () { setParam("page", String(b[1])); });
      box.appendChild(btn);
    });
  }

  function render() {
    var p = params();
    document.querySelectorAll("#filters select").forEach(function (s) { s.value = p.get(s.dataset.filter) || ""; });
    var sel = eps.filter(function (ep) {
      return filters.every(function (f) { return !p.has(f) || value(ep, f) === p.get(f); });
    });
    var per = Math.max(1, parseInt(p.get("per"), 10) || data.per_page);
    var pages = Math.max(1, Math.ceil(sel.length / per));
    var page = Math.min(pages, Math.max(1, parseInt(p.get("page"), 10) || 1));
    var shown = sel.slice((page - 1) * per, page * per);
    var g = document.getElementById("gallery");
    g.replaceChildren.apply(g, shown.map(card));
    var count = document.getElementById("count");
    count.dataset.shown = shown.length; count.dataset.matching = sel.length;
    count.dataset.page = page; count.dataset.pages = pages;
    count.textContent = sel.length + " of " + eps.length + " episodes match; page " + page + " of " + pages +
      " (" + shown.length + " shown)";
    pager(page, pages);
  }

  function sortable(table) {
    table.querySelectorAll("th").forEach(function (th, i) {
      th.addEventListener("click", function () {
        var asc = !th.classList.contains("asc");
        table.querySelectorAll("th").forEach(function (h) { h.classList.remove("asc", "desc"); });
        th.classList.add(asc ? "asc" : "desc");
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var r = numSort(a.cells[i].textContent, b.cells[i].textContent);
          return asc ? r : -r;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  }

  document.querySelectorAll("[data-go]").forEach(function (a) {
    a.addEventListener("click", function (e) {
      e.preventDefault();
      document.getElementById(a.dataset.go).scrollIntoView();
    });
  });
  document.querySelectorAll("table.sortable").forEach(sortable);
  buildFilters();
  window.addEventListener("hashchange", render);
  render();
})();
