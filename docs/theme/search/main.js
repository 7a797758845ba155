// The site's search, run in the page itself so that it works where users open the site: from
// disk (file://), where browsers refuse the web worker and the XMLHttpRequest that MkDocs' own
// search uses. The index comes as a script (search/search_index.js, written at build time by
// docs/theme/hooks.py from MkDocs' search_index.json) and is searched with lunr (search/lunr.js,
// MkDocs' copy), both loaded before this file. Replaces MkDocs' search/main.js (theme override).
(function () {
  "use strict";
  var data = window.axoSearchIndex;
  var index = null;
  var documents = {};
  var minLength = 3;

  function joinUrl(base, path) {
    if (path.charAt(0) === "/") return path;
    return base.charAt(base.length - 1) === "/" ? base + path : base + "/" + path;
  }

  function escapeHtml(value) {
    return value.replace(/&/g, "&amp;").replace(/"/g, "&quot;").replace(/</g, "&lt;")
        .replace(/>/g, "&gt;");
  }

  function buildIndex() {
    if (data.config && data.config.separator) {
      lunr.tokenizer.separator = new RegExp(data.config.separator);
    }
    if (data.config && data.config.min_search_length) {
      minLength = data.config.min_search_length;
    }
    index = lunr(function () {
      var builder = this;
      builder.field("title");
      builder.field("text");
      builder.ref("location");
      data.docs.forEach(function (doc) {
        builder.add(doc);
        documents[doc.location] = doc;
      });
    });
  }

  function show(results) {
    var box = document.getElementById("mkdocs-search-results");
    while (box.firstChild) box.removeChild(box.firstChild);
    if (results.length === 0) {
      box.insertAdjacentHTML("beforeend", "<p>" +
          (box.getAttribute("data-no-results-text") || "No results found") + "</p>");
      return;
    }
    results.forEach(function (doc) {
      box.insertAdjacentHTML("beforeend", '<article><h3><a href="' +
          joinUrl(base_url, doc.location) + '">' + escapeHtml(doc.title) + "</a></h3><p>" +
          escapeHtml(doc.text.substring(0, 200)) + "</p></article>");
    });
  }

  function search() {
    var query = document.getElementById("mkdocs-search-query").value;
    if (query.length < minLength) {
      show([]);
      return;
    }
    var found;
    try {
      found = index.search(query);
    } catch (e) {  // lunr's query syntax (a lone "+" or ":"): search the words instead
      found = index.search(query.replace(/[^\w\s]/g, " "));
    }
    show(found.map(function (r) { return documents[r.ref]; }));
  }

  function termFromLocation() {
    var m = /[?&]q=([^&]*)/.exec(window.location.search);
    return m ? decodeURIComponent(m[1].replace(/\+/g, "%20")) : "";
  }

  var input = document.getElementById("mkdocs-search-query");
  if (!input) return;
  if (!data || typeof lunr === "undefined") {
    document.getElementById("mkdocs-search-results").textContent =
        "The search index did not load (search/search_index.js).";
    return;
  }
  buildIndex();
  input.addEventListener("keyup", search);
  input.addEventListener("input", search);
  var term = termFromLocation();
  if (term) {
    input.value = term;
    search();
  }
})();
