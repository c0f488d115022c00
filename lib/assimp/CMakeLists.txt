# dec::assimp: surface import through assimp. In progress.
