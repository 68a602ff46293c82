"""Graph search on the grid: BFS, DFS, Dijkstra, greedy, A*, weighted A*, bidirectional A*."""
