// Render the formulas of a page with the KaTeX shipped in docs/assets/katex (no network).
// pymdownx.arithmatex (generic mode) wraps them in \( \) and \[ \].
document$.subscribe(({ body }) => {
  renderMathInElement(body, {
    delimiters: [
      { left: "\\(", right: "\\)", display: false },
      { left: "\\[", right: "\\]", display: true },
    ],
    ignoredClasses: ["highlight", "md-typeset__scrollwrap"],
  });
});
